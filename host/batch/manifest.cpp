#include "batch/manifest.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "io/file_reading.h"

namespace envbake {

using json = nlohmann::ordered_json;

namespace {

// Floats as the shortest decimal that reads back to the same float (0.45f is 0.45, not 0.449999988).
double shortest(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  for (int digits = 1; digits <= 9; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtof(buf, nullptr) == v) break;
  }
  return std::strtod(buf, nullptr);
}
json rgbJson(const Rgb& c) { return json::array({shortest(c[0]), shortest(c[1]), shortest(c[2])}); }
Rgb rgbOf(const json& a) { return {a.at(0).get<float>(), a.at(1).get<float>(), a.at(2).get<float>()}; }

// A closed choice, by its name (host/batch/settings_enums.h); a name envbake does not write is an error.
template <NamedEnum E>
E choice(const json& j, const char* key, const char* fallback) {
  const std::string v = j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : fallback;
  if (const std::optional<E> e = parseName<E>(v)) return *e;
  throw ManifestError(std::string(key) + " '" + v + "' is not a name envbake writes");
}

std::string text(const json& j, const char* key) { return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : ""; }

std::optional<std::vector<int>> brightOf(const json& j) {
  if (!j.contains("sample_bright_texels")) return std::nullopt;
  return j["sample_bright_texels"].get<std::vector<int>>();
}

ManifestSpecular specularOf(const json& s) {
  ManifestSpecular r;
  r.error_target = s.value("error_target", 0.01);
  for (const json& lv : s.at("levels"))
    r.levels.push_back({lv.at("level").get<int>(), lv.at("face_size").get<int>(), lv.at("roughness").get<double>(),
                        lv.at("alpha").get<double>(), text(lv, "method"), brightOf(lv)});
  if (s.contains("levels_auto") && s["levels_auto"].contains("dropped"))
    for (const json& d : s["levels_auto"]["dropped"])
      r.dropped.push_back({d.at("level").get<int>(), d.at("face_size").get<int>(), d.at("read_from").get<int>(),
                           d.at("roughness").get<double>(), d.at("alpha").get<double>()});
  return r;
}

ManifestIrradiance irradianceOf(const json& s) {
  ManifestIrradiance r;
  r.cube_size = s.at("cube_size").get<int>();
  r.error_target = s.value("error_target", 0.01);
  if (s.contains("form")) r.cube_written = s["form"].value("written", "both") != "sh9";
  r.sample_bright_texels = brightOf(s);
  if (s.contains("sh9")) {
    std::array<std::array<double, 3>, 9> e{};
    const json& E = s["sh9"].at("irradiance");
    for (int b = 0; b < 9; ++b)
      for (int c = 0; c < 3; ++c) e[b][c] = E.at(b).at(c).get<double>();
    r.sh9_irradiance = e;
  }
  return r;
}

ManifestDfg dfgOf(const json& s) {
  ManifestDfg r;
  r.size = s.at("size").get<int>();
  r.multiscatter = s.value("variant", "") == "multiscatter";
  if (s.contains("error")) r.error_target = s["error"].value("error_target", 1e-3);
  return r;
}

ManifestCdf cdfOf(const json& s) {
  ManifestCdf r;
  r.width = s.at("width").get<int>();
  r.height = s.at("height").get<int>();
  r.mis_compensation = s.at("mis_compensation").get<bool>();
  return r;
}

ManifestInput inputOf(const json& in) {
  ManifestInput r;
  if (in.contains("path") && in["path"].is_string()) r.path = in["path"].get<std::string>();
  if (in.contains("procedural") && in["procedural"].is_object()) r.procedural = proceduralFromJson(in["procedural"]);
  r.sha256 = text(in, "sha256");
  r.spec_sha256 = text(in, "spec_sha256");
  r.layout = choice<InputLayout>(in, "layout", "auto");
  r.scale = in.value("scale", 1.0);
  if (in.contains("yaw_deg")) r.rotation_deg = in["yaw_deg"].value("rotation_deg", 0.0);
  return r;
}

}  // namespace

json proceduralJson(const ProceduralSpec& p) {
  json j{{"procedural", name(p.kind)}, {"width", p.width}};
  if (p.kind == ProceduralKind::Sky) {
    j["zenith"] = rgbJson(p.zenith);
    j["horizon"] = rgbJson(p.horizon);
    j["ground"] = rgbJson(p.ground);
    j["sun_radiance"] = rgbJson(p.sun_radiance);
    j["sun_elevation_deg"] = p.sun_elevation_deg;
    j["sun_azimuth_deg"] = p.sun_azimuth_deg;
    j["sun_diameter_deg"] = p.sun_diameter_deg;
  } else if (p.kind == ProceduralKind::Constant) {
    j["value"] = rgbJson(p.value);
  } else {
    j["value"] = rgbJson(p.value);
    j["background"] = rgbJson(p.background);
    j["elevation_deg"] = p.elevation_deg;
    j["azimuth_deg"] = p.azimuth_deg;
  }
  return j;
}

ProceduralSpec proceduralFromJson(const json& j) {
  ProceduralSpec p;
  p.kind = choice<ProceduralKind>(j, "procedural", "");
  p.width = j.at("width").get<int>();
  if (p.kind == ProceduralKind::Sky) {
    p.zenith = rgbOf(j.at("zenith"));
    p.horizon = rgbOf(j.at("horizon"));
    p.ground = rgbOf(j.at("ground"));
    p.sun_radiance = rgbOf(j.at("sun_radiance"));
    p.sun_elevation_deg = j.at("sun_elevation_deg").get<double>();
    p.sun_azimuth_deg = j.at("sun_azimuth_deg").get<double>();
    p.sun_diameter_deg = j.at("sun_diameter_deg").get<double>();
  } else {
    p.value = rgbOf(j.at("value"));
    if (p.kind == ProceduralKind::Point) {
      p.background = rgbOf(j.at("background"));
      p.elevation_deg = j.at("elevation_deg").get<double>();
      p.azimuth_deg = j.at("azimuth_deg").get<double>();
    }
  }
  return p;
}

ManifestFile manifestFile(json entry) {
  ManifestFile f;
  f.path = text(entry, "path");
  f.product = choice<Product>(entry, "product", "");
  f.format = text(entry, "format");
  f.image_format = parseName<ImageFormat>(f.format);
  const bool cubeLevel = f.product == Product::Specular || f.product == Product::Irradiance;  // (the preview's layout is prose)
  if (cubeLevel && f.image_format && !entry.contains("face"))
    f.layout = choice<OutputLayout>(entry, "layout", "faces");
  f.face = text(entry, "face");
  f.pixel = text(entry, "pixel");
  f.preset = text(entry, "preset");
  if (f.image_format == ImageFormat::Png && entry.contains("decode"))
    f.ldr_encoding = choice<LdrEncoding>(entry, "encoding", "rgbm");
  f.array = text(entry, "array");
  f.level = entry.value("level", -1);
  f.range = entry.value("range", 0.0);
  f.gamma = entry.value("gamma", 0.0);
  f.json = std::move(entry);
  return f;
}

json manifestJson(const Manifest& m) {
  json files = json::array();
  for (const ManifestFile& f : m.files) files.push_back(f.json);
  return json{{"format_version", m.format_version}, {"envbake_version", m.envbake_version},
              {"job", m.job},           {"input", m.input_json},
              {"device", m.device},     {"products", m.products_json},
              {"files", files},         {"bytes", m.bytes.is_null() ? json::object() : m.bytes},
              {"timings_ms", m.timings_ms},
              {"warnings", m.warnings}};
}

Manifest manifestFromJson(const json& j, const std::string& path) {
  Manifest m;
  m.format_version = j.value("format_version", 0);
  if (m.format_version != 1)
    throw ManifestError(path + ": format_version " + j.value("format_version", json(nullptr)).dump() +
                        " (this envbake reads 1)");
  if (!j.contains("files") || !j.contains("input") || !j.contains("products"))
    throw ManifestError(path + ": lacks files, input or products");
  try {
    m.envbake_version = text(j, "envbake_version");
    m.job = j.value("job", json::object());
    m.settings_sha256 = text(m.job, "settings_sha256");
    m.input_json = j["input"];
    m.input = inputOf(m.input_json);
    m.device = j.value("device", json::object());
    m.products_json = j["products"];
    m.bytes = j.value("bytes", json::object());
    const json& p = m.products_json;
    if (p.contains("specular")) m.products.specular = specularOf(p["specular"]);
    if (p.contains("irradiance")) m.products.irradiance = irradianceOf(p["irradiance"]);
    if (p.contains("dfg")) m.products.dfg = dfgOf(p["dfg"]);
    if (p.contains("cdf")) m.products.cdf = cdfOf(p["cdf"]);
    for (const json& f : j["files"]) m.files.push_back(manifestFile(f));
    m.timings_ms = j.value("timings_ms", json::object());
    for (const json& w : j.value("warnings", json::array())) m.warnings.push_back(w.get<std::string>());
  } catch (const std::exception& e) {
    throw ManifestError(path + ": " + e.what());
  }
  return m;
}

Manifest readManifest(const std::string& path) {
  std::string bytes;
  try {
    bytes = readFileBytes(path);
  } catch (const std::exception& e) {
    throw ManifestError(e.what());
  }
  json j;
  try {
    j = json::parse(bytes);
  } catch (const std::exception& e) {
    throw ManifestError(path + ": not valid JSON: " + e.what());
  }
  return manifestFromJson(j, path);
}

}  // namespace envbake
