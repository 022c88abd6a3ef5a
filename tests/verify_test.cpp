// envbake verify (host/tools/verify.cpp): a fresh bake passes every check in every format; a tampered level, a missing
// file, a non-finite texel and a changed input each fail, naming what is wrong; the CLI's exit codes.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_support.h"
#include "tools/verify.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {

int run(const std::string& args) {
  const int rc = std::system((std::string(ENVBAKE_EXE) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Multiplies every value of an image file by k (or sets texel 0 to NaN), keeping its format.
void tamper(const fs::path& p, float k, bool nan = false) {
  auto in = OIIO::ImageInput::open(p.string());
  ASSERT_TRUE(in) << p;
  OIIO::ImageSpec spec = in->spec();
  std::vector<float> px(size_t(spec.width) * spec.height * spec.nchannels);
  ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
  in->close();
  for (float& v : px) v *= k;
  if (nan) px[0] = NAN;
  auto out = OIIO::ImageOutput::create(p.string());
  ASSERT_TRUE(out && out->open(p.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
  out->close();
}

// A 512 x 256 copy of a real map with a sun, baked into a 32 cube in four formats with every product.
fs::path bakeSmall(const std::string& name) {
  const fs::path d = test::scratchFolder("verify_" + name);
  std::ofstream(d / "job.yaml")
      << "output_dir: .\njobs:\n  - name: v\n    input: " ENVBAKE_SOURCE_DIR "/tests/data/pedestrian_overpass_512.hdr\n"
         "    cube_size: 32\n    cdf: {width: 128, alias: true}\n    formats:\n"
         "      - {format: exr, pixel: half}\n"
         "      - {format: exr, pixel: float, layout: strip}\n"
         "      - {format: png, preset: filament}\n"
         "      - {format: hdr}\n";
  EXPECT_EQ(run("bake -q " + (d / "job.yaml").string()), 0);
  return d / "v";
}

}  // namespace

TEST(Verify, AFreshBakeMeetsEveryTargetInEveryFormat) {
  const fs::path job = bakeSmall("fresh");
  VerifyOptions opt;
  opt.texels = 300;
  const VerifyReport r = verifyBake(job.string(), opt);
  EXPECT_TRUE(r.problems.empty()) << r.problems.front();
  size_t specular = 0;
  double worst = 0;
  for (const VerifyCheck& c : r.checks) {
    EXPECT_TRUE(c.pass) << c.product << " " << c.level << " " << c.files << ": " << c.error << " > " << c.target << " " << c.note;
    if (c.product == "specular") ++specular, worst = std::max(worst, c.error);
  }
  // 3 levels (32, 16, 8) x 4 formats; plus irradiance x 4, SH9, DFG x 2, CDF x 4.
  EXPECT_EQ(specular, 3u * 4u);
  EXPECT_EQ(r.checks.size(), 12u + 4u + 1u + 2u + 4u);
  std::printf("[ measured ] verify of pedestrian_overpass at cube 32: %zu checks pass, worst specular relRMSE %.3f%%\n",
              r.checks.size(), 100 * worst);
  EXPECT_TRUE(r.ok());
}

TEST(Verify, ATamperedLevelMissesItsTargetAndNamesTheLevelAndFile) {
  const fs::path job = bakeSmall("tampered");
  tamper(job / "specular" / "m2_pz.exr", 1.3f);
  VerifyOptions opt;
  opt.texels = 300;
  const VerifyReport r = verifyBake(job.string(), opt);
  EXPECT_FALSE(r.ok());
  for (const VerifyCheck& c : r.checks) {
    const bool hit = c.product == "specular" && c.level == 2 && c.files == "specular/m2_{face}.exr (half)";
    EXPECT_EQ(c.pass, !hit) << c.product << " " << c.level << " " << c.files << ": " << c.error;
    if (hit) {
      EXPECT_GT(c.error, 0.03);
      EXPECT_EQ(c.worst_at.substr(0, 2), "+Z");
    }
  }
  EXPECT_EQ(run("verify -q " + job.string()), 1);
}

TEST(Verify, AMissingFileOrANonFiniteTexelIsAProblem) {
  const fs::path job = bakeSmall("broken");
  fs::remove(job / "specular" / "m1_nx.hdr");
  tamper(job / "irradiance" / "px.exr", 1.0f, true);
  VerifyOptions opt;
  opt.texels = 100;
  const VerifyReport r = verifyBake(job.string(), opt);
  EXPECT_FALSE(r.ok());
  bool missing = false, nonfinite = false;
  for (const std::string& p : r.problems) {
    missing |= p.find("specular/m1_nx.hdr") != std::string::npos && p.find("missing") != std::string::npos;
    nonfinite |= p.find("irradiance/{face}.exr") != std::string::npos && p.find("non-finite") != std::string::npos;
  }
  EXPECT_TRUE(missing);
  EXPECT_TRUE(nonfinite);
}

TEST(Verify, AChangedInputIsReportedAndAMovedOneIsFoundWithInput) {
  const fs::path d = test::scratchFolder("verify_input");
  fs::copy_file(test::dataMap("st_fagans_interior_512.hdr"), d / "map.hdr");
  std::ofstream(d / "job.yaml") << "output_dir: .\njobs:\n  - {name: v, input: map.hdr, cube_size: 16, dfg: false}\n";
  ASSERT_EQ(run("bake -q " + (d / "job.yaml").string()), 0);
  fs::rename(d / "map.hdr", d / "moved.hdr");
  EXPECT_EQ(run("verify -q " + (d / "v").string()), 2);  // the input is gone: nothing can be checked
  EXPECT_EQ(run("verify -q --texels 100 --input " + (d / "moved.hdr").string() + " " + (d / "v").string()), 0);
  // Another file in its place: not the baked input.
  fs::copy_file(test::dataMap("venice_sunset_512.hdr"), d / "map.hdr");
  const VerifyReport r = verifyBake((d / "v").string(), VerifyOptions{});
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_NE(r.problems[0].find("is not the baked input"), std::string::npos) << r.problems[0];
  EXPECT_TRUE(r.checks.empty());
}

TEST(Verify, AFolderWithoutAManifestExitsTwo) {
  const fs::path d = test::scratchFolder("verify_empty");
  EXPECT_EQ(run("verify " + d.string()), 2);
  EXPECT_THROW(verifyBake(d.string(), VerifyOptions{}), VerifyError);
  EXPECT_EQ(run("verify --help"), 0);
}

// The degenerate maps verify too: black (every product 0, the CDFs uniform) and constant (every product the constant),
// both regenerated on the device from the manifest's procedural spec; and cubes of face 1 and 2.
TEST(Verify, BlackConstantAndTinyBakesVerify) {
  const fs::path d = test::scratchFolder("verify_degenerate");
  std::ofstream(d / "job.yaml")
      << "output_dir: .\njobs:\n"
         "  - {name: black, input: {procedural: constant, width: 64, value: [0, 0, 0]}, cube_size: 8, cdf: true}\n"
         "  - {name: grey, input: {procedural: constant, width: 64, value: [0.5, 0.5, 0.5]}, cube_size: 8, cdf: true}\n"
         "  - {name: one, input: {procedural: sky, width: 64}, cube_size: 1, dfg: false}\n"
         "  - {name: two, input: {procedural: sky, width: 64}, cube_size: 2, specular: {levels: 2}, dfg: false}\n";
  ASSERT_EQ(run("bake -q " + (d / "job.yaml").string()), 0);
  for (const char* job : {"black", "grey", "one", "two"}) {
    const VerifyReport r = verifyBake((d / job).string(), VerifyOptions{});
    EXPECT_TRUE(r.problems.empty()) << job << ": " << r.problems.front();
    for (const VerifyCheck& c : r.checks)
      EXPECT_TRUE(c.pass) << job << " " << c.product << " " << c.level << " " << c.files << ": " << c.measure << " "
                          << c.error << " > " << c.target << " " << c.note;
    EXPECT_FALSE(r.checks.empty()) << job;
  }
}

// A BC6H cube of a map with a sun: its error sits on a few texels beside the sun, so verify adds the storage's error
// on the very texels it compares (host/products/storage_error.h), exact at a recorded subset size and bounded by the
// worst stored texel at another; a level whose blocks were wiped misses its target.
TEST(Verify, ABc6hCubeIsCheckedWithItsStorageErrorOnTheTexelsCompared) {
  const fs::path d = test::scratchFolder("verify_bc6h");
  std::ofstream(d / "job.yaml")
      << "output_dir: .\njobs:\n  - name: v\n    input: " ENVBAKE_SOURCE_DIR "/tests/data/pedestrian_overpass_512.hdr\n"
         "    cube_size: 64\n    dfg: false\n    formats: [{format: ktx2, pixel: bc6h}]\n";
  ASSERT_EQ(run("bake -q " + (d / "job.yaml").string()), 0);
  const fs::path job = d / "v";
  for (int texels : {reference::kVerifySubsets[0], 200}) {
    VerifyOptions opt;
    opt.texels = texels;
    const VerifyReport r = verifyBake(job.string(), opt);
    size_t containers = 0;
    for (const VerifyCheck& c : r.checks) {
      EXPECT_TRUE(c.pass) << texels << " " << c.files << ": " << c.error << " > " << c.target << " " << c.note;
      if (c.files.find("(bc6h)") == std::string::npos || c.level != 0) continue;
      ++containers;
      const bool exact = texels == reference::kVerifySubsets[0];
      EXPECT_NE(c.note.find(exact ? "on these texels" : "bounded by the level's worst texel"), std::string::npos)
          << c.note;
      std::printf("[ measured ] verify --texels %d, BC6H level 0: relRMSE %.3f%%, target %.3f%% (%s)\n", texels,
                  100 * c.error, 100 * c.target, c.note.c_str());
    }
    EXPECT_EQ(containers, 1u);
  }
  // Wipe level 0's blocks (the KTX2 level index: level 0's byteOffset and byteLength at bytes 80 and 88).
  const fs::path ktx = job / "specular.ktx2";
  std::fstream f(ktx, std::ios::in | std::ios::out | std::ios::binary);
  ASSERT_TRUE(f) << ktx;
  uint64_t at = 0, length = 0;
  f.seekg(80), f.read(reinterpret_cast<char*>(&at), 8), f.read(reinterpret_cast<char*>(&length), 8);
  f.seekp(std::streamoff(at)), f.write(std::string(length, '\0').data(), std::streamsize(length));
  f.close();
  VerifyOptions opt;
  opt.texels = reference::kVerifySubsets[0];
  const VerifyReport r = verifyBake(job.string(), opt);
  for (const VerifyCheck& c : r.checks) {
    if (c.files.find("(bc6h)") != std::string::npos) {
      EXPECT_EQ(c.pass, c.level != 0) << c.level << " " << c.note;
    }
  }
  EXPECT_FALSE(r.ok());
}
