// envbake view: the viewer's HTTP server (cpp-httplib), on 127.0.0.1 only, GET and HEAD only.
//   /                    the page (host/view/web/viewer.html)
//   /web/<name>          its scripts (host/view/web/, embedded in the executable)
//   /lib/<name>          three.js and pako from the system (view/web_libraries.h)
//   /jobs.json           the job folders served: [{"index", "name", "folder"}]
//   /jobs/<i>/<path>     a file under job folder i, by view/served_path.h's rule (no listing, nothing outside)
// Anything else is 404; any other method is 405.
#pragma once
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <vector>

namespace envbake {

struct ViewOptions {
  std::vector<std::filesystem::path> jobs;  // each a finished bake's folder (it holds manifest.json)
  int port = 0;                             // 0: a free port
};

// Checks the folders and the libraries, binds 127.0.0.1, writes the URL as the first line of `out` (flushed), and
// serves until `stop` returns true (polled every 50 ms). Throws std::runtime_error naming the folder, the library
// or the port when it cannot start.
void serveViewer(const ViewOptions& options, std::ostream& out, const std::function<bool()>& stop);

}  // namespace envbake
