// envbake view's server (host/view): what it serves, what it refuses, where it listens. Requests go through
// cpp-httplib's client; no browser is needed (tests/browser draws the page).
#include <gtest/gtest.h>
#include <httplib.h>

#include <csignal>
#include <fstream>

#include "test_support.h"
#include "view/served_path.h"

namespace envbake::test {
namespace {

namespace fs = std::filesystem;

struct RunningViewer {
  Spawned process;
  int port = 0;
};

// A tiny finished-looking job folder (the server checks only for manifest.json) with a lock and a temporary file, a
// secret beside it, and a link inside it that points at the secret.
fs::path jobFolder() {
  const fs::path d = scratchFolder("view_server");
  fs::create_directories(d / "job" / "specular");
  std::ofstream(d / "job" / "manifest.json") << "{\"files\": []}";
  std::ofstream(d / "job" / "specular" / "m0_px.exr") << "pixels";
  std::ofstream(d / "job" / ".envbake.lock");
  std::ofstream(d / "job" / "specular" / ".m0_px.exr.tmp1") << "half written";
  std::ofstream(d / "secret.txt") << "outside";
  fs::create_symlink(d / "secret.txt", d / "job" / "link.txt");
  return d;
}

RunningViewer startViewer(const fs::path& job, const fs::path& log, const std::vector<std::string>& env = {}) {
  RunningViewer v{spawnEnvbake({"view", job.string()}, log, env), 0};
  if (waitForLog(v.process, "http://127.0.0.1:", 60)) {
    const std::string t = readText(log);
    v.port = std::stoi(t.substr(t.find("127.0.0.1:") + 10));
  }
  return v;
}

int status(httplib::Client& c, const std::string& path) {
  const auto r = c.Get(path);
  return r ? r->status : -1;
}

TEST(ViewServer, ServesThePageTheLibrariesAndTheJobsFilesOnly) {
  const fs::path d = jobFolder();
  const RunningViewer v = startViewer(d / "job", d / "view.log");
  ASSERT_GT(v.port, 0) << readText(d / "view.log");
  httplib::Client c("127.0.0.1", v.port);
  EXPECT_EQ(status(c, "/"), 200);
  EXPECT_EQ(status(c, "/web/viewer.js"), 200);
  EXPECT_EQ(status(c, "/lib/three.min.js"), 200);
  EXPECT_EQ(status(c, "/jobs.json"), 200);
  EXPECT_EQ(status(c, "/jobs/0/manifest.json"), 200);
  EXPECT_EQ(status(c, "/jobs/0/specular/m0_px.exr"), 200);
  for (const char* refused : {"/jobs/0/../secret.txt", "/jobs/0/%2e%2e/secret.txt", "/jobs/0/specular/../../secret.txt",
                              "/jobs/0//etc/passwd", "/jobs/0/./manifest.json", "/jobs/0/link.txt", "/jobs/0/specular",
                              "/jobs/0/specular/", "/jobs/0/", "/jobs/1/manifest.json", "/jobs/0/%5c..%5csecret.txt",
                              "/lib/../../../etc/passwd", "/web/missing.js", "/etc/passwd", "/jobs/0/.envbake.lock"})
    EXPECT_EQ(status(c, refused), 404) << refused;
  const auto post = c.Post("/jobs/0/manifest.json", "x", "text/plain");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
  kill(v.process.pid, SIGTERM);
  EXPECT_EQ(waitExit(v.process), 0);
}

// The listening socket is bound to 127.0.0.1, never to every address: /proc/net/tcp lists it as 0100007F:<port>.
TEST(ViewServer, ListensOnLoopbackOnly) {
  const fs::path d = jobFolder();
  const RunningViewer v = startViewer(d / "job", d / "view.log");
  ASSERT_GT(v.port, 0) << readText(d / "view.log");
  char port[8];
  std::snprintf(port, sizeof port, "%04X", v.port);
  const std::string tcp = readText("/proc/net/tcp");
  EXPECT_NE(tcp.find(std::string("0100007F:") + port), std::string::npos);
  EXPECT_EQ(tcp.find(std::string("00000000:") + port), std::string::npos);
  kill(v.process.pid, SIGINT);
  EXPECT_EQ(waitExit(v.process), 0);
}

TEST(ViewServer, RefusesAFolderWithoutAManifestAndSaysWhenThreeJsIsMissing) {
  const fs::path d = jobFolder();
  const CommandResult none = runEnvbake("view " + d.string());
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.output.find("no manifest.json"), std::string::npos) << none.output;
  const CommandResult missing = runShell("ENVBAKE_THREE_JS=" + (d / "nowhere").string() + " " + ENVBAKE_EXE +
                                         " view " + (d / "job").string());
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.output.find("libjs-three"), std::string::npos) << missing.output;
}

TEST(ViewServer, ServedPathRule) {
  const fs::path d = jobFolder();
  EXPECT_TRUE(servedFile(d / "job", "manifest.json").has_value());
  EXPECT_TRUE(servedFile(d / "job", "specular/m0_px.exr").has_value());
  for (const char* bad : {"", "/manifest.json", "../secret.txt", "specular/../manifest.json", "a//b", "specular",
                          "link.txt", "missing.json", "specular\\m0_px.exr", ".envbake.lock", "specular/.m0_px.exr.tmp1"})
    EXPECT_FALSE(servedFile(d / "job", bad).has_value()) << bad;
}

}  // namespace
}  // namespace envbake::test
