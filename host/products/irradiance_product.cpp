#include "products/irradiance_product.h"

#include "products/leanest_encoding.h"
#include "reference/level_sample.h"

#include <cstdio>
#include <mutex>

#include "io/atomic_file.h"
#include "io/cube_writer.h"
#include "products/container_files.h"
#include "gpu/opencl_runtime.h"
#include "core/stopwatch.h"

namespace envbake {

using json = nlohmann::ordered_json;

namespace {

json shJson(const Sh9& c) {
  json a = json::array();
  for (const auto& v : c) a.push_back({v[0], v[1], v[2]});
  return a;
}

json errJson(const ShError& e) {
  return {{"rel_rmse", e.rel_rmse},
          {"max_rel_error", e.max_rel_error},
          {"most_negative", e.most_negative},
          {"most_negative_over_mean", e.mean > 0 ? e.most_negative / e.mean : 0.0}};
}

json windowJson(const IrradianceSettings& is, const IrradianceResult& ir) {
  json window{{"mode", name(is.sh_window)}};
  if (ir.window_cutoff > 0) {
    window["cutoff"] = ir.window_cutoff;
    window["band_factors"] = {ir.window[0], ir.window[1], ir.window[2]};
    window["error"] = errJson(ir.sh_error_windowed);
    window["definition"] = "Hann: band l scaled by (1 + cos(pi l / cutoff)) / 2, 0 for l >= cutoff; the "
                           "coefficients above are unwindowed";
  } else if (is.sh_window == ShWindow::Auto) {
    window["note"] = "not needed: the unwindowed reconstruction is nowhere negative";
  }
  return window;
}

json sh9Json(const IrradianceSettings& is, const IrradianceResult& ir) {
  return {{"basis", "docs/conventions.md: real orthonormal, order Y00, Y1-1, Y10, Y11, Y2-2, Y2-1, Y20, Y21, Y22, "
                    "world (x, y, z), +Y up"},
          {"radiance", shJson(ir.radiance)},
          {"irradiance", shJson(ir.irradiance)},
          {"irradiance_scale", "E_lm = A_l L_lm, A0 = pi, A1 = 2pi/3, A2 = pi/4; E(n)/pi = irradiance texel value"},
          {"error", errJson(ir.sh_error)},
          {"error_against", "the irradiance cube, every texel; luminance; worst texel relative to max(Y, 1% of mean)"},
          {"window", windowJson(is, ir)}};
}

// Which files hold the irradiance (irradiance.form), and why.
struct FormChoice {
  bool sh9 = true, cube = true;
  std::string why;
};

FormChoice chooseForm(IrradianceForm form, const ShError& e, double target) {
  switch (form) {
    case IrradianceForm::Both: return {true, true, "both asked for"};
    case IrradianceForm::Sh9: return {true, false, "sh9 asked for"};
    case IrradianceForm::Cube: return {false, true, "cube asked for"};
    case IrradianceForm::Auto: break;
  }
  char why[160];
  const bool fits = e.rel_rmse <= target;
  std::snprintf(why, sizeof why, "auto: SH9 is %.3g%% off the cube (relRMSE), %s the error target %.3g%%",
                100 * e.rel_rmse, fits ? "within" : "above", 100 * target);
  return {fits, !fits, why};
}

json formJson(IrradianceForm form, const FormChoice& c) {
  return {{"requested", name(form)}, {"written", c.sh9 && c.cube ? "both" : c.sh9 ? "sh9" : "cube"}, {"why", c.why}};
}

json sectionJson(const IrradianceSettings& is, const IrradianceResult& ir, const FormChoice& form) {
  return {{"cube_size", ir.cube.size},
          {"form", formJson(is.form, form)},
          {"texel_value", "(1/pi) integral L(l) max(0, n.l) dl (docs/conventions.md)"},
          {"method", "GGX prefiltering at alpha 1 (the cosine lobe): exact bright texels + quadrature over every "
                     "texel of a 32^2-per-face level of the remainder"},
          {"bright_texels", ir.bright_texels},
          {"preparation", ir.shared_preparation ? "the specular chain's: its bright texels and its pyramid's 32^2 level"
                                                : "its own: a bright-texel split and a 32^2-per-face remainder cube"},
          {"error_target", 0.01},
          {"error", {{"estimated_rel_rmse", 3e-4},
                     {"basis", "measured against the brute-force reference on the eight real maps and suns of "
                               "1e2..1e6: at most 0.030% relRMSE (tests/irradiance_test.cpp, bench/speed-accuracy)"}}},
          {"sh9", sh9Json(is, ir)},
          {"cube_ms", ir.cube_ms},
          {"sh_ms", ir.sh_ms}};
}

void warnShError(const IrradianceSettings& is, const IrradianceResult& ir, std::vector<std::string>& warnings) {
  if (ir.sh_error.rel_rmse <= is.sh_max_error) return;
  char w[256];
  std::snprintf(w, sizeof w,
                "SH9 irradiance is %.1f%% off the irradiance cube (relRMSE; worst texel %.0f%%, most negative "
                "%.3g): above sh_max_error %.1f%%, prefer the irradiance cube",
                100 * ir.sh_error.rel_rmse, 100 * ir.sh_error.max_rel_error, ir.sh_error.most_negative,
                100 * is.sh_max_error);
  warnings.push_back(w);
}

}  // namespace

std::string sh9Text(const std::string& source, const IrradianceResult& ir) {
  std::string t = "# SH9 of " + source +
                  "\n# basis and order: docs/conventions.md (Y00, Y1-1, Y10, Y11, Y2-2, Y2-1, Y20, Y21, Y22), "
                  "world +Y up\n# radiance L_lm = integral L Y_lm dw; irradiance E_lm = A_l L_lm "
                  "(A0 = pi, A1 = 2pi/3, A2 = pi/4); E(n) / pi is the irradiance texel value\n";
  const char* names[9] = {"Y00", "Y1-1", "Y10", "Y11", "Y2-2", "Y2-1", "Y20", "Y21", "Y22"};
  char line[256];
  for (const auto& [label, c] : {std::pair{"radiance", &ir.radiance}, {"irradiance", &ir.irradiance}}) {
    t += std::string("\n") + label + " (r g b)\n";
    for (int b = 0; b < 9; ++b) {
      std::snprintf(line, sizeof line, "%-5s %.9g %.9g %.9g\n", names[b], (*c)[b][0], (*c)[b][1], (*c)[b][2]);
      t += line;
    }
  }
  std::snprintf(line, sizeof line,
                "\nSH9 against the irradiance cube: relRMSE %.4g, worst texel %.4g, most negative %.4g\n",
                ir.sh_error.rel_rmse, ir.sh_error.max_rel_error, ir.sh_error.most_negative);
  return t + line;
}

IrradianceProduct bakeIrradianceProduct(const ProductContext& cx, const SpecularSource* shared) {
  IrradianceProduct out;
  const IrradianceSettings& is = cx.job.irradiance_settings;
  Stopwatch sw;
  cx.say("irradiance");
  {
    std::lock_guard lock(cx.cl.deviceMutex());
    out.baked = bakeIrradiance(cx.cl, cx.env.image, is, cx.env.inputCube(), shared);
  }
  const IrradianceResult& ir = out.baked;
  requireFinite(ir.cube.rgb, "the irradiance cube");
  out.result.timings_ms.push_back({"irradiance", sw.lapMs()});
  const FormChoice form = chooseForm(is.form, ir.sh_error, cx.job.specular_settings.error_target);
  createFolder(cx.dir / "irradiance");
  json files = json::array();
  json encodingChoices = json::array();
  if (form.cube) {
    const std::vector<OutputFormat> formats =
        chooseLeanestEncodings(cx.job.formats, {&ir.cube}, cx.job.specular_settings.error_target, encodingChoices);
    writeCubeProduct(cx.dir, {cx.job.name, "irradiance", 0}, ir.cube, formats, {{"product", "irradiance"}}, files,
                     out.result.warnings);
  }
  if (form.sh9) {
    const std::string source = cx.job.input.is_procedural ? std::string("a procedural map") : cx.job.input.path;
    writeTextAtomically((cx.dir / "irradiance/sh9.txt").string(), sh9Text(source, ir));
    files.push_back({{"path", "irradiance/sh9.txt"}, {"product", "irradiance"}, {"format", "text"},
                     {"encoding", "SH9 radiance and irradiance coefficients, one basis function a line"}});
  }
  out.result.addFiles(files);
  if (form.cube)
    writeCubeContainers(cx, "irradiance", {{&ir.cube, {{"level", 0}, {"face_size", ir.cube.size}}}}, out.result);
  out.result.section = sectionJson(is, ir, form);
  if (!encodingChoices.empty()) out.result.section["format_choice"] = encodingChoices;
  if (form.cube)
    out.result.section["sample_bright_texels"] = reference::brightTexels(ir.cube, reference::kVerifySubsets[1] / 2);
  if (form.sh9) warnShError(is, ir, out.result.warnings);
  out.result.timings_ms.push_back({"irradiance_write", sw.lapMs()});
  return out;
}

}  // namespace envbake
