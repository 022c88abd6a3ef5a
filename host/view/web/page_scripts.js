// The scripts every page of the viewer needs, loaded in order: pako and three.js from the system (/lib/), the
// EXRLoader's inflate shim, EXRLoader, then the viewer's loaders and shading. A page script awaits
// envbakeScripts before it starts.
"use strict";

const envbakeScripts = (async function () {
  const sources = ["/lib/pako_inflate.min.js", "/lib/three.min.js", "/web/exr_zip_shim.js", "/lib/EXRLoader.js",
                   "/web/viewer_containers.js",
                   "/web/viewer_assets.js", "/web/viewer_shading.js"];
  for (const src of sources)
    await new Promise((resolve, reject) => {
      const s = document.createElement("script");
      s.src = src;
      s.onload = resolve;
      s.onerror = () => reject(new Error(src + " did not load"));
      document.head.appendChild(s);
    });
})();
