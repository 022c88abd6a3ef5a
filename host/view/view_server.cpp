#include "view/view_server.h"

#include <httplib.h>

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <thread>

#include "io/file_reading.h"
#include "view/served_path.h"
#include "view/web_assets.h"
#include "view/web_libraries.h"

namespace envbake {

namespace fs = std::filesystem;

namespace {

const char* contentType(const fs::path& p) {
  static const std::map<std::string, const char*> types = {
      {".html", "text/html; charset=utf-8"}, {".js", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},   {".json", "application/json"},
      {".png", "image/png"},                 {".txt", "text/plain; charset=utf-8"},
      {".svg", "image/svg+xml"},             {".gltf", "model/gltf+json"}};
  const auto it = types.find(p.extension().string());
  return it == types.end() ? "application/octet-stream" : it->second;
}

void sendFile(httplib::Response& res, const fs::path& file) {
  try {
    res.set_content(readFileBytes(file.string()), contentType(file));
    res.set_header("Cache-Control", "no-store");
  } catch (const std::exception&) {
    res.status = 404;
  }
}

std::vector<fs::path> checkedJobs(const std::vector<fs::path>& jobs) {
  if (jobs.empty()) throw std::runtime_error("envbake view: no job folder given");
  std::vector<fs::path> out;
  for (const fs::path& j : jobs) {
    std::error_code ec;
    if (!fs::is_directory(j, ec)) throw std::runtime_error(j.string() + ": not a folder");
    if (!fs::is_regular_file(j / "manifest.json", ec))
      throw std::runtime_error(j.string() + ": no manifest.json (not a finished bake; run envbake bake first)");
    out.push_back(fs::canonical(j));
  }
  return out;
}

std::string jobsJson(const std::vector<fs::path>& jobs) {
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < jobs.size(); ++i)
    list.push_back({{"index", i}, {"name", jobs[i].filename().string()}, {"folder", jobs[i].string()}});
  return list.dump();
}

void addPageRoutes(httplib::Server& server) {
  server.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(embeddedWebAssets().at("viewer.html"), "text/html; charset=utf-8");
  });
  server.Get(R"(/web/([A-Za-z0-9_.-]+))", [](const httplib::Request& req, httplib::Response& res) {
    const auto& assets = embeddedWebAssets();
    const auto it = assets.find(req.matches[1]);
    if (it == assets.end()) res.status = 404;
    else res.set_content(it->second, contentType(it->first));
  });
}

void addLibraryRoutes(httplib::Server& server, const std::vector<WebLibraryFile>& libs) {
  server.Get(R"(/lib/([A-Za-z0-9_.-]+))", [libs](const httplib::Request& req, httplib::Response& res) {
    for (const WebLibraryFile& f : libs)
      if (f.name == req.matches[1].str()) return sendFile(res, f.path);
    res.status = 404;
  });
}

void addJobRoutes(httplib::Server& server, const std::vector<fs::path>& jobs) {
  const std::string list = jobsJson(jobs);
  server.Get("/jobs.json", [list](const httplib::Request&, httplib::Response& res) {
    res.set_content(list, "application/json");
    res.set_header("Cache-Control", "no-store");
  });
  server.Get(R"(/jobs/(\d{1,6})/(.+))", [jobs](const httplib::Request& req, httplib::Response& res) {
    const size_t index = std::stoul(req.matches[1].str());
    const auto file = index < jobs.size() ? servedFile(jobs[index], req.matches[2].str()) : std::nullopt;
    if (!file) res.status = 404;
    else sendFile(res, *file);
  });
}

// GET and HEAD only: anything else is answered 405 before routing.
void refuseOtherMethods(httplib::Server& server) {
  server.set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    if (req.method == "GET" || req.method == "HEAD") return httplib::Server::HandlerResponse::Unhandled;
    res.status = 405;
    res.set_header("Allow", "GET, HEAD");
    return httplib::Server::HandlerResponse::Handled;
  });
}

}  // namespace

void serveViewer(const ViewOptions& options, std::ostream& out, const std::function<bool()>& stop) {
  const std::vector<fs::path> jobs = checkedJobs(options.jobs);
  const std::vector<WebLibraryFile> libs = findWebLibraries();
  httplib::Server server;
  refuseOtherMethods(server);
  addPageRoutes(server);
  addLibraryRoutes(server, libs);
  addJobRoutes(server, jobs);
  const std::string host = "127.0.0.1";
  int port = options.port;
  if (port == 0) port = server.bind_to_any_port(host);
  else if (!server.bind_to_port(host, port)) port = -1;
  if (port <= 0)
    throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(options.port) +
                             " (in use, or not allowed)");
  out << "http://" << host << ":" << port << "/" << std::endl;
  std::thread listener([&server] { server.listen_after_bind(); });
  while (!stop()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  server.stop();
  listener.join();
}

}  // namespace envbake
