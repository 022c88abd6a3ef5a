// Headless Chromium for the browser test: WebGL2 over SwiftShader, which needs no GPU
// (chromium --headless=new --no-sandbox --enable-unsafe-swiftshader --use-angle=swiftshader).
#pragma once
#include <filesystem>
#include <string>

namespace envbake::test {

// Why the browser test cannot run here ("" when it can): Chromium or the viewer's JavaScript libraries missing.
std::string browserMissing();

// The page's DOM once it has loaded and its scripts have run (--dump-dom; virtual time lets fetches and timers run
// out first). Throws std::runtime_error with Chromium's output when it fails.
std::string dumpDom(const std::string& url);
// A screenshot of the page at width x height (--screenshot).
void screenshot(const std::string& url, const std::filesystem::path& png, int width, int height);

// The text of <pre id="ID">...</pre> in a dumped DOM, HTML entities &amp; &lt; &gt; &quot; undone; "" when absent.
std::string elementText(const std::string& dom, const std::string& id);

}  // namespace envbake::test
