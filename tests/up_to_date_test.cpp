// host/batch/up_to_date.cpp: the decision a batch makes before each job, on a small real bake. Each way a bake stops
// holding (no manifest, an unreadable one, another envbake, changed settings, changed input content, a missing
// file, a preview now wanted) gives its own reason; an untouched bake is "unchanged".
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "batch/bake.h"
#include "batch/job_schema.h"
#include "test_support.h"
#include "batch/up_to_date.h"

using namespace envbake;
using namespace envbake::test;
namespace fs = std::filesystem;

namespace {

struct Baked {
  fs::path dir;
  ParsedJobFile parsed;
  const Job& job() const { return parsed.file.jobs.front(); }
};

// A 64x32 copy of a real map, baked at cube 8 with every default product but the preview.
Baked bakeSmall(const std::string& name, const std::string& extra = "") {
  Baked b;
  b.dir = scratchFolder(name);
  fs::copy_file(dataMap("venice_sunset_512.hdr"), b.dir / "map.hdr");
  std::ofstream(b.dir / "job.yaml") << "output_dir: out\njobs:\n  - {name: j, input: map.hdr, cube_size: 8" << extra
                                    << "}\n";
  b.parsed = parseJobFile((b.dir / "job.yaml").string());
  EXPECT_TRUE(b.parsed.ok());
  const JobResult r = bakeJob(runtime(), b.parsed.file, b.job(), {}, BakeRunOptions{false});
  EXPECT_TRUE(r.ok) << r.error;
  return b;
}

fs::path manifestPath(const Baked& b) { return b.dir / "out" / "j" / "manifest.json"; }

void editManifest(const Baked& b, const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json m = nlohmann::json::parse(std::ifstream(manifestPath(b)));
  edit(m);
  std::ofstream(manifestPath(b)) << m.dump(2);
}

}  // namespace

TEST(UpToDate, AnUntouchedBakeIsUnchanged) {
  const Baked b = bakeSmall("utd_unchanged");
  const UpToDate u = upToDate(b.parsed.file, b.job(), BakeRunOptions{false});
  EXPECT_TRUE(u.yes);
  EXPECT_EQ(u.reason, "unchanged");
}

TEST(UpToDate, EachChangeGivesItsReason) {
  const Baked b = bakeSmall("utd_reasons");
  const BakeRunOptions noPreview{false};
  // A preview now wanted, where the bake wrote none.
  EXPECT_EQ(upToDate(b.parsed.file, b.job(), BakeRunOptions{true}).reason, "no preview.png yet");
  // Settings: any effective setting changes the hash.
  Job other = b.job();
  other.rotation_deg = 10;
  EXPECT_EQ(upToDate(b.parsed.file, other, noPreview).reason, "settings changed");
  other = b.job();
  other.specular_settings.error_target = 0.02;
  EXPECT_EQ(upToDate(b.parsed.file, other, noPreview).reason, "settings changed");
  // A missing file.
  fs::remove(b.dir / "out" / "j" / "dfg" / "dfg.png");
  EXPECT_EQ(upToDate(b.parsed.file, b.job(), noPreview).reason, "file missing: dfg/dfg.png");
  // The input's content, not its time stamp.
  std::ofstream(b.dir / "map.hdr", std::ios::app) << " ";
  EXPECT_EQ(upToDate(b.parsed.file, b.job(), noPreview).reason, "input content changed");
}

TEST(UpToDate, TheManifestDecidesFirst) {
  const Baked b = bakeSmall("utd_manifest");
  const BakeRunOptions noPreview{false};
  editManifest(b, [](nlohmann::json& m) { m["envbake_version"] = "0.1.0"; });
  EXPECT_EQ(upToDate(b.parsed.file, b.job(), noPreview).reason, "baked by envbake 0.1.0");
  std::ofstream(manifestPath(b)) << "{ not json";
  EXPECT_EQ(upToDate(b.parsed.file, b.job(), noPreview).reason, "the manifest does not parse");
  fs::remove(manifestPath(b));
  EXPECT_EQ(upToDate(b.parsed.file, b.job(), noPreview).reason, "no manifest yet");
}

TEST(UpToDate, AProceduralJobComparesItsSpecNotItsTexels) {
  const fs::path dir = scratchFolder("utd_procedural");
  std::ofstream(dir / "job.yaml") << "output_dir: out\njobs:\n  - {name: j, input: {procedural: sky, width: 64}, "
                                     "cube_size: 8}\n";
  const ParsedJobFile p = parseJobFile((dir / "job.yaml").string());
  ASSERT_TRUE(p.ok());
  ASSERT_TRUE(bakeJob(runtime(), p.file, p.file.jobs[0], {}, BakeRunOptions{false}).ok);
  EXPECT_TRUE(upToDate(p.file, p.file.jobs[0], BakeRunOptions{false}).yes);
  Job brighter = p.file.jobs[0];
  brighter.input.procedural.sun_radiance[0] *= 2;
  EXPECT_EQ(upToDate(p.file, brighter, BakeRunOptions{false}).reason, "settings changed");
}
