#include "products/preview_product.h"

#include "products/preview.h"
#include "core/stopwatch.h"

namespace envbake {

ProductResult bakePreviewProduct(const ProductContext& cx, const SpecularChain* chain, const CubeMap* irradiance,
                                 const DfgLut* dfg) {
  ProductResult out;
  Stopwatch sw;
  cx.say("preview");
  PreviewInput pin;
  if (chain)
    for (const SpecularLevel& lv : chain->levels) {
      pin.specular.push_back(&lv.cube);
      pin.specular_roughness.push_back(lv.plan.roughness);
    }
  pin.irradiance = irradiance;
  pin.dfg = dfg;
  const PreviewImage pv = renderPreview(pin);
  writePreview((cx.dir / "preview.png").string(), pv);
  const PreviewLayout lay = previewLayout(int(pin.specular.size()), pin.irradiance != nullptr);
  out.files.push_back(manifestFile(
      {{"path", "preview.png"},
       {"product", "preview"},
       {"width", pv.width},
       {"height", pv.height},
       {"format", "png"},
       {"pixel", "uint8"},
       {"channels", "RGBA (alpha 255)"},
       {"encoding", "sRGB of the ACES fitted curve (Narkowicz 2015) of exposure * linear; for looking at, not "
                    "for loading"},
       {"exposure", pv.exposure},
       {"log_average_luminance", pv.log_average_luminance},
       {"layout", "row 1: level 0 as a lat-long; row 2: specular levels 1.. and the irradiance cube as lat-longs; "
                  "then spheres of roughness 0, 0.2 ... 1 lit by the baked maps: metal (f0 0.95), then dielectric "
                  "(f0 0.04, albedo 0.8); host/products/preview.h"},
       {"brdf", pin.dfg ? "the baked DFG LUT" : "Karis' EnvBRDFApprox (the job bakes no DFG LUT)"},
       {"thumbnails", lay.levels.size() + (pin.irradiance ? 1 : 0)}}));
  out.timings_ms.push_back({"preview", sw.lapMs()});
  return out;
}

}  // namespace envbake
