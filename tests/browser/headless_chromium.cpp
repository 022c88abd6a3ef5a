#include "browser/headless_chromium.h"

#include <stdexcept>

#include "test_support.h"
#include "view/web_libraries.h"

namespace envbake::test {

namespace {

const char* kChromium =
    "timeout 300 chromium --headless=new --no-sandbox --enable-unsafe-swiftshader --use-angle=swiftshader "
    "--disable-gpu-sandbox --no-first-run --virtual-time-budget=120000 ";

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
}

}  // namespace

std::string browserMissing() {
  if (runShell("command -v chromium >/dev/null").code != 0)
    return "chromium is not installed (scripts/deps --browser installs it)";
  try {
    findWebLibraries();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string dumpDom(const std::string& url) {
  const CommandResult r = runShell(std::string(kChromium) + "--dump-dom '" + url + "' 2>/dev/null");
  if (r.code != 0) throw std::runtime_error("chromium --dump-dom " + url + " exited " + std::to_string(r.code));
  return r.output;
}

void screenshot(const std::string& url, const std::filesystem::path& png, int width, int height) {
  const CommandResult r = runShell(std::string(kChromium) + "--window-size=" + std::to_string(width) + "," +
                                   std::to_string(height) + " --screenshot='" + png.string() + "' '" + url + "' 2>&1");
  if (r.code != 0 || !std::filesystem::exists(png))
    throw std::runtime_error("chromium --screenshot " + url + " failed:\n" + r.output);
}

std::string elementText(const std::string& dom, const std::string& id) {
  const std::string open = "<pre id=\"" + id + "\">";
  const size_t a = dom.find(open);
  if (a == std::string::npos) return "";
  const size_t b = dom.find("</pre>", a);
  std::string s = dom.substr(a + open.size(), b == std::string::npos ? std::string::npos : b - a - open.size());
  replaceAll(s, "&lt;", "<");
  replaceAll(s, "&gt;", ">");
  replaceAll(s, "&quot;", "\"");
  replaceAll(s, "&amp;", "&");
  return s;
}

}  // namespace envbake::test
