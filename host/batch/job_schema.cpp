#include "batch/job_schema.h"

#include <yaml-cpp/yaml.h>

#include "batch/engine_presets.h"
#include "batch/path_template.h"
#include "io/file_reading.h"
#include "io/map_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <fnmatch.h>
#include <map>

#include <cctype>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

namespace envbake {

namespace fs = std::filesystem;

std::string SchemaError::str() const {
  std::ostringstream s;
  s << file;
  if (line > 0) s << ":" << line << ":" << column;
  s << ": ";
  if (!key.empty()) s << key << ": ";
  s << message;
  return s.str();
}

static size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closestKey(const std::string& key, const std::vector<std::string>& known) {
  std::string best;
  size_t bestD = std::max<size_t>(2, key.size() / 3) + 1;
  for (auto& k : known) {
    const size_t d = editDistance(key, k);
    if (d < bestD) {
      bestD = d;
      best = k;
    }
  }
  return best;
}

namespace {

// Reads one job file, collecting errors as it goes.
class Reader {
 public:
  Reader(std::string file, std::vector<SchemaError>& errors) : file_(std::move(file)), errors_(errors) {}

  void error(const YAML::Node& at, const std::string& key, const std::string& msg) {
    SchemaError e{file_, 0, 0, key, msg};
    if (at.IsDefined() && at.Mark().line >= 0) {
      e.line = at.Mark().line + 1;
      e.column = at.Mark().column + 1;
    }
    errors_.push_back(e);
  }

  // Reports keys of map that are not in known; returns false when the node is not a map.
  bool checkMap(const YAML::Node& map, const std::string& where, const std::vector<std::string>& known) {
    if (!map.IsMap()) {
      error(map, where, "expected a map of settings");
      return false;
    }
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string k = clipped(it->first.Scalar());
      if (std::find(known.begin(), known.end(), k) == known.end()) {
        std::string msg = "unknown key";
        if (auto s = closestKey(k, known); !s.empty()) msg += " (did you mean '" + s + "'?)";
        else if (known.empty()) msg += " (this version has no settings here)";
        else {
          msg += "; known keys:";
          for (auto& kk : known) msg += " " + kk;
        }
        error(it->first, join(where, k), msg);
      }
    }
    return true;
  }

  static std::string join(const std::string& where, const std::string& k) { return where.empty() ? k : where + "." + k; }

  bool number(const YAML::Node& n, const std::string& key, double& out, double lo, double hi) {
    double v;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
      error(n, key, "expected a number, got " + describe(n));
      return false;
    }
    if (v < lo || v > hi) {
      std::ostringstream s;
      s << v << " is out of range [" << lo << ", " << hi << "]";
      error(n, key, s.str());
      return false;
    }
    out = v;
    return true;
  }

  bool integer(const YAML::Node& n, const std::string& key, int& out, int lo, int hi) {
    long long v;
    if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
      error(n, key, "expected an integer, got " + describe(n));
      return false;
    }
    if (v < lo || v > hi) {
      error(n, key, std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return false;
    }
    out = int(v);
    return true;
  }

  bool boolean(const YAML::Node& n, const std::string& key, bool& out) {
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, out)) {
      error(n, key, "expected true or false, got " + describe(n));
      return false;
    }
    return true;
  }

  bool string(const YAML::Node& n, const std::string& key, std::string& out) {
    if (!n.IsScalar()) {
      error(n, key, "expected a string, got " + describe(n));
      return false;
    }
    if (n.Scalar().size() > kMaxJobFileString) {
      error(n, key, "a string of " + std::to_string(n.Scalar().size()) + " characters, over the limit of " +
                        std::to_string(kMaxJobFileString));
      return false;
    }
    out = n.Scalar();
    return true;
  }

  // A list no longer than `most` (the limits in job_schema.h); else false, with the error.
  bool bounded(const YAML::Node& n, const std::string& key, size_t most) {
    if (!n.IsSequence() || n.size() <= most) return true;
    error(n, key, "a list of " + std::to_string(n.size()) + " entries, over the limit of " + std::to_string(most));
    return false;
  }

  // One of allowed, by its name (host/batch/settings_enums.h); the message lists them in order.
  template <NamedEnum E>
  bool choice(const YAML::Node& n, const std::string& key, E& out, const std::vector<E>& allowed = allValues<E>()) {
    std::string v;
    if (!string(n, key, v)) return false;
    const std::optional<E> e = parseName<E>(v);
    if (e && std::find(allowed.begin(), allowed.end(), *e) != allowed.end()) {
      out = *e;
      return true;
    }
    std::vector<std::string> names;
    for (E a : allowed) names.push_back(name(a));
    std::string msg = "'" + v + "' is not one of";
    for (auto& a : names) msg += " " + a;
    if (auto s = closestKey(v, names); !s.empty()) msg += " (did you mean '" + s + "'?)";
    error(n, key, msg);
    return false;
  }

  // A colour: one non-negative number (grey) or [r, g, b].
  bool rgb(const YAML::Node& n, const std::string& key, Rgb& out) {
    auto comp = [&](const YAML::Node& c, float& dst) {
      double v;
      if (!c.IsScalar() || !YAML::convert<double>::decode(c, v) || !std::isfinite(v) || v < 0 || v > 3.0e38) {
        error(c, key, "expected a non-negative finite number, got " + describe(c));
        return false;
      }
      dst = float(v);
      return true;
    };
    if (n.IsScalar()) {
      float v;
      if (!comp(n, v)) return false;
      out = {v, v, v};
      return true;
    }
    if (n.IsSequence() && n.size() == 3) {
      Rgb c;
      for (int i = 0; i < 3; ++i)
        if (!comp(n[i], c[i])) return false;
      out = c;
      return true;
    }
    error(n, key, "expected a number or [r, g, b], got " + describe(n));
    return false;
  }

  // A product block: false skips it, true or a map of settings bakes it.
  bool product(const YAML::Node& n, const std::string& key, bool& enabled, const std::vector<std::string>& known) {
    bool b;
    if (n.IsScalar() && YAML::convert<bool>::decode(n, b)) {
      enabled = b;
      return true;
    }
    if (n.IsMap()) {
      enabled = true;
      return checkMap(n, key, known);
    }
    if (n.IsNull()) {
      enabled = true;
      return true;
    }
    error(n, key, "expected false or a map of settings, got " + describe(n));
    return false;
  }

  static std::string describe(const YAML::Node& n) {
    if (n.IsNull()) return "nothing";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a map";
    return "'" + clipped(n.Scalar()) + "'";
  }

  // A value as an error message quotes it: at most 80 characters.
  static std::string clipped(const std::string& s) { return s.size() <= 80 ? s : s.substr(0, 77) + "..."; }

 private:
  std::string file_;
  std::vector<SchemaError>& errors_;
};

const std::vector<std::string> kTopKeys{"output_dir", "device", "defaults", "include", "jobs"};

// defaults merged under a job: keys the job sets win; maps present in both are merged the same way, key by key.
YAML::Node mergeUnder(const YAML::Node& defaults, const YAML::Node& job) {
  if (!defaults || !defaults.IsMap() || !job.IsMap()) return job;
  YAML::Node out = YAML::Clone(job);
  for (auto it = defaults.begin(); it != defaults.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (!out[k]) out[k] = YAML::Clone(it->second);
    else if (out[k].IsMap() && it->second.IsMap()) out[k] = mergeUnder(it->second, out[k]);
  }
  return out;
}

bool hasWildcard(const std::string& p) { return p.find_first_of("*?[") != std::string::npos; }
const std::vector<std::string> kJobKeys{"name", "input", "rotation_deg", "cube_size", "specular", "irradiance",
                                        "dfg",  "cdf",   "gltf_light",   "formats"};
const std::vector<std::string> kSpecularKeys{"levels",  "min_face_size", "error_target",
                                             "samples", "method",        "roughness_mapping"};
const std::vector<std::string> kDfgKeys{"size", "multiscatter"};
const std::vector<std::string> kCdfKeys{"width", "alias", "mis_compensation"};
const std::vector<std::string> kIrradianceKeys{"cube_size", "sh_window", "sh_max_error", "form"};
const std::vector<Engine> kNamedEngines{Engine::Filament, Engine::Gltf,  Engine::Bevy, Engine::Babylon,
                                        Engine::Unity,    Engine::Unreal, Engine::Three};
// env is written only by the babylon preset's entry (and entries that name it).
const std::vector<ImageFormat> kWrittenFormats{ImageFormat::Exr, ImageFormat::Png, ImageFormat::Hdr,
                                               ImageFormat::Ktx2, ImageFormat::Dds, ImageFormat::Env};
const std::vector<PngPreset> kNamedOrCustomPresets{PngPreset::Karis,    PngPreset::Three,   PngPreset::Three16,
                                                   PngPreset::PlayCanvas, PngPreset::Filament, PngPreset::Babylon,
                                                   PngPreset::Custom};

void readProcedural(Reader& r, const YAML::Node& n, const std::string& key, ProceduralSpec& p) {
  if (!r.choice(n["procedural"], key + ".procedural", p.kind)) return;
  std::vector<std::string> known{"procedural", "width"};
  if (p.kind == ProceduralKind::Sky)
    known.insert(known.end(), {"zenith", "horizon", "ground", "sun_radiance", "sun_elevation_deg", "sun_azimuth_deg",
                               "sun_diameter_deg"});
  else if (p.kind == ProceduralKind::Constant) known.push_back("value");
  else known.insert(known.end(), {"value", "background", "elevation_deg", "azimuth_deg"});
  r.checkMap(n, key, known);
  if (n["width"]) {
    if (r.integer(n["width"], key + ".width", p.width, 4, 16384) && p.width % 2)
      r.error(n["width"], key + ".width", "must be even (the map is width x width/2)");
  }
  auto colour = [&](const char* k, Rgb& c) {
    if (n[k]) r.rgb(n[k], key + "." + k, c);
  };
  auto num = [&](const char* k, double& v, double lo, double hi) {
    if (n[k]) r.number(n[k], key + "." + k, v, lo, hi);
  };
  colour("zenith", p.zenith);
  colour("horizon", p.horizon);
  colour("ground", p.ground);
  colour("sun_radiance", p.sun_radiance);
  colour("value", p.value);
  colour("background", p.background);
  num("sun_elevation_deg", p.sun_elevation_deg, -90, 90);
  num("sun_azimuth_deg", p.sun_azimuth_deg, -360, 360);
  num("sun_diameter_deg", p.sun_diameter_deg, 1e-4, 90);
  num("elevation_deg", p.elevation_deg, -90, 90);
  num("azimuth_deg", p.azimuth_deg, -360, 360);
}

// The PNG keys of one format: encoding, preset, range (a number or auto), gamma, range_cap.
void readPngSettings(Reader& r, const YAML::Node& f, const std::string& k, OutputFormat& of) {
  if (f["encoding"]) r.choice(f["encoding"], k + ".encoding", of.encoding);
  if (f["preset"]) r.choice(f["preset"], k + ".preset", of.preset, kNamedOrCustomPresets);
  if (const YAML::Node rg = f["range"]; rg) {
    if (rg.IsScalar() && rg.Scalar() == "auto") of.range = -1;
    else r.number(rg, k + ".range", of.range, 1.0, 65536.0);
  }
  if (f["gamma"]) r.number(f["gamma"], k + ".gamma", of.gamma, 0.1, 10.0);
  if (f["range_cap"]) r.number(f["range_cap"], k + ".range_cap", of.range_cap, 1.0, 65536.0);
  if (of.preset == PngPreset::Custom && !(f["range"] && f["gamma"]))
    r.error(f, k + ".preset", "custom needs range (a number or auto) and gamma");
}

// The keys a format entry may have, for its format.
std::vector<std::string> formatKeys(ImageFormat f) {
  std::vector<std::string> known{"format", "engine", "path", "frame"};
  switch (f) {
    case ImageFormat::Exr: known.insert(known.end(), {"layout", "pixel", "compression"}); break;
    case ImageFormat::Png: known.insert(known.end(), {"layout", "encoding", "preset", "range", "gamma", "range_cap"}); break;
    case ImageFormat::Hdr: known.push_back("layout"); break;
    case ImageFormat::Ktx2: known.insert(known.end(), {"pixel", "supercompression"}); break;
    case ImageFormat::Dds: known.push_back("pixel"); break;
    case ImageFormat::Env: break;
  }
  return known;
}

bool isAutoFormat(const YAML::Node& f) { return f["format"] && f["format"].IsScalar() && f["format"].Scalar() == "auto"; }

// format: auto, with `among` (default every StoredEncoding): the faces layout only, and no engine (a preset fixes
// its encoding).
std::optional<OutputFormat> autoFormat(Reader& r, const YAML::Node& f, const std::string& k) {
  OutputFormat of;
  of.auto_among = allValues<StoredEncoding>();
  r.checkMap(f, k, {"format", "among", "path", "frame"});
  if (f["engine"]) r.error(f["engine"], k + ".engine", "an engine preset fixes its encoding; leave out format: auto");
  if (const YAML::Node a = f["among"]; a) {
    if (!a.IsSequence() || a.size() == 0) {
      r.error(a, k + ".among", "expected a non-empty list of rgbm, rgbd, half, float, got " + Reader::describe(a));
      return std::nullopt;
    }
    if (!r.bounded(a, k + ".among", kMaxJobFileList.among)) return std::nullopt;
    of.auto_among.clear();
    for (size_t i = 0; i < a.size(); ++i) {
      StoredEncoding e{};
      if (r.choice(a[i], k + ".among[" + std::to_string(i) + "]", e)) of.auto_among.push_back(e);
    }
    if (of.auto_among.empty()) return std::nullopt;
  }
  return of;
}

// The format an entry starts from: its engine's preset, then its own format key.
std::optional<OutputFormat> formatBase(Reader& r, const YAML::Node& f, const std::string& k) {
  OutputFormat of;
  if (f["engine"]) {
    Engine e = Engine::None;
    if (!r.choice(f["engine"], k + ".engine", e, kNamedEngines)) return std::nullopt;
    of = enginePreset(e).format;
  } else if (!f["format"]) {
    r.error(f, k + ".format", "missing (exr, png, hdr, ktx2, dds, or an engine: such as engine: filament)");
    return std::nullopt;
  }
  if (f["format"] && !r.choice(f["format"], k + ".format", of.format, kWrittenFormats)) return std::nullopt;
  return of;
}

// path: a template (host/batch/path_template.h) checked for unknown fields and escapes from the job's folder.
void readPath(Reader& r, const YAML::Node& n, const std::string& k, OutputFormat& of) {
  if (!r.string(n, k, of.path)) return;
  if (const std::string why = pathTemplateError(of.path, isContainer(of.format)); !why.empty())
    r.error(n, k, "'" + of.path + "' " + why);
}

// One entry of formats; nothing when it has no valid format.
std::optional<OutputFormat> readFormat(Reader& r, const YAML::Node& f, const std::string& k) {
  if (!f.IsMap()) {
    r.error(f, k, "expected a map such as {format: exr, pixel: half} or {engine: filament}");
    return std::nullopt;
  }
  if (isAutoFormat(f)) {
    std::optional<OutputFormat> of = autoFormat(r, f, k);
    if (of && f["frame"]) r.choice(f["frame"], k + ".frame", of->frame);
    if (of && f["path"]) readPath(r, f["path"], k + ".path", *of);
    return of;
  }
  std::optional<OutputFormat> base = formatBase(r, f, k);
  if (!base) return std::nullopt;
  OutputFormat of = *base;
  const bool exr = of.format == ImageFormat::Exr, png = of.format == ImageFormat::Png;
  const bool gpu = of.format == ImageFormat::Ktx2 || of.format == ImageFormat::Dds;
  r.checkMap(f, k, formatKeys(of.format));
  if (f["pixel"] && exr) r.choice(f["pixel"], k + ".pixel", of.exr.pixel);
  if (f["pixel"] && gpu) {
    if (f["pixel"].IsScalar() && f["pixel"].Scalar() == "auto") of.container.pixel_auto = true;
    else r.choice(f["pixel"], k + ".pixel", of.container.pixel);
  }
  if (f["supercompression"]) r.choice(f["supercompression"], k + ".supercompression", of.container.supercompression);
  if (f["compression"]) r.choice(f["compression"], k + ".compression", of.exr.compression);
  if (f["frame"]) r.choice(f["frame"], k + ".frame", of.frame);
  if (f["path"]) readPath(r, f["path"], k + ".path", of);
  if (f["layout"]) {
    if (exr) r.choice(f["layout"], k + ".layout", of.layout);
    else r.choice(f["layout"], k + ".layout", of.layout, {OutputLayout::Faces, OutputLayout::Equirect});
  }
  if (png) readPngSettings(r, f, k, of);
  return of;
}

// The files one format entry would write, named by what they hold, for the collision check: two levels and every
// face stand for all of them.
std::vector<std::pair<std::string, std::string>> sampleFiles(const OutputFormat& f, const std::string& job) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!f.auto_among.empty()) {  // format: auto writes PNG or EXR files: either name is taken, once
    OutputFormat png = f, exr = f;
    png.auto_among.clear(), exr.auto_among.clear();
    png.format = ImageFormat::Png;
    for (const auto& file : sampleFiles(png, job)) out.push_back(file);
    for (const auto& file : sampleFiles(exr, job))
      if (std::find(out.begin(), out.end(), file) == out.end()) out.push_back(file);
    return out;
  }
  const bool container = isContainer(f.format);
  std::vector<std::string> products{"specular"};
  if (f.format != ImageFormat::Env) products.push_back("irradiance");
  if (f.format == ImageFormat::Ktx2) products.push_back("dfg");
  std::vector<std::string> faces{"px", "nx", "py", "ny", "pz", "nz"};
  if (container || f.layout != OutputLayout::Faces) faces = {f.layout == OutputLayout::Strip ? "cube" : "equirect"};
  for (const std::string& product : products)
    for (int level = 0; level < (container || product != "specular" ? 1 : 2); ++level)
      for (const std::string& face : faces) {
        const std::string tmpl = f.path.empty() ? defaultPathTemplate(product, container) : f.path;
        const PathFields pf{job, product, level, face, name(f.format)};
        std::string what = product + (container ? "" : (product == "specular" ? " level " + std::to_string(level) : "") +
                                                          (faces.size() > 1 ? " face " + face : ""));
        out.emplace_back(fs::path(expandPath(tmpl, pf)).lexically_normal().string(), what);
      }
  return out;
}

// No two files of a job's formats may share a name: within an entry (a template without {face} or {level}) or
// across entries (two entries of one format and layout need paths of their own).
void checkPathsDistinct(Reader& r, const YAML::Node& n, const std::string& key, const std::vector<OutputFormat>& out) {
  std::map<std::string, std::pair<size_t, std::string>> seen;
  for (size_t i = 0; i < out.size(); ++i) {
    const YAML::Node at = n[i]["path"] ? n[i]["path"] : n[i];
    const std::string k = key + "[" + std::to_string(i) + "]" + (n[i]["path"] ? ".path" : "");
    for (const auto& [path, what] : sampleFiles(out[i], "job")) {
      auto [it, fresh] = seen.emplace(path, std::make_pair(i, what));
      if (fresh) continue;
      const auto& [j, whatBefore] = it->second;
      if (j == i) r.error(at, k, "gives " + whatBefore + " and " + what + " the same file name " + path +
                                     ": add {face}, {level} or {product}");
      else r.error(at, k, "writes " + path + ", as " + key + "[" + std::to_string(j) + "] does: give one of them a "
                          "path: of its own (fields {job} {product} {level} {face} {ext})");
      return;
    }
  }
}

void readFormats(Reader& r, const YAML::Node& n, const std::string& key, std::vector<OutputFormat>& out) {
  if (!n.IsSequence() || n.size() == 0) {
    r.error(n, key, "expected a non-empty list of formats such as [{format: exr, pixel: half}], got " +
                        Reader::describe(n));
    return;
  }
  if (!r.bounded(n, key, kMaxJobFileList.formats)) return;
  out.clear();
  bool all = true;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::optional<OutputFormat> of = readFormat(r, n[i], key + "[" + std::to_string(i) + "]");
    if (of) out.push_back(*of);
    all = all && of;
  }
  if (all) checkPathsDistinct(r, n, key, out);
}

// The job's name: required unless the input is a glob (which names its jobs), well formed, and unique.
void readName(Reader& r, const YAML::Node& jn, const std::string& k, bool glob, std::set<std::string>& names,
              Job& job) {
  static const std::regex nameRe("[A-Za-z0-9_.-]+");
  if (!jn["name"] && !glob) r.error(jn, k + ".name", "missing");
  else if (jn["name"] && r.string(jn["name"], k + ".name", job.name)) {
    if (!std::regex_match(job.name, nameRe) || job.name == "." || job.name == "..")
      r.error(jn["name"], k + ".name", "'" + job.name + "' must match [A-Za-z0-9_.-]+ and not be . or ..");
    else if (!glob && !names.insert(job.name).second)
      r.error(jn["name"], k + ".name", "duplicate job name '" + job.name + "'");
  }
}

// A map path, resolved against the job file's folder: a glob (expanded later), a {face} pattern, or one file.
void readInputPath(Reader& r, const YAML::Node& n, const std::string& key, const fs::path& base, InputSpec& in) {
  std::string written;
  if (!r.string(n, key, written)) return;
  in.path = (base / written).lexically_normal().string();
  std::error_code ec;
  if (hasWildcard(in.path)) {
    // A glob: one job per matching file (expandGlob).
  } else if (in.path.find("{face}") != std::string::npos) {
    try {
      facePaths(in.path);
    } catch (const std::exception& e) {
      r.error(n, key, e.what());
    }
  } else if (!fs::is_regular_file(in.path, ec)) {
    r.error(n, key, "file not found: " + in.path);
  }
}

// input: a path, {path, layout, scale}, or {procedural: ...}.
void readInput(Reader& r, const YAML::Node& jn, const std::string& k, const fs::path& base, InputSpec& input) {
  const YAML::Node in = jn["input"];
  if (!in) r.error(jn, k + ".input", "missing: a map path, {path: ..., layout: ...} or {procedural: sky}");
  else if (in.IsMap() && in["procedural"]) {
    input.is_procedural = true;
    readProcedural(r, in, k + ".input", input.procedural);
  } else if (in.IsMap()) {
    r.checkMap(in, k + ".input", {"path", "layout", "scale"});
    if (!in["path"]) r.error(in, k + ".input.path", "missing (or give procedural: sky, constant or point)");
    else readInputPath(r, in["path"], k + ".input.path", base, input);
    if (in["layout"]) r.choice(in["layout"], k + ".input.layout", input.layout);
    if (in["scale"]) r.number(in["scale"], k + ".input.scale", input.scale, 1e-12, 1e12);
  } else {
    readInputPath(r, in, k + ".input", base, input);
  }
}

void readSpecular(Reader& r, const YAML::Node& sp, const std::string& k, SpecularSettings& ss) {
  const std::string sk = k + ".specular.";
  if (sp["levels"] && sp["levels"].IsScalar() && sp["levels"].Scalar() == "auto") ss.levels_auto = true;
  else if (sp["levels"]) r.integer(sp["levels"], sk + "levels", ss.levels, 1, 13);
  if (sp["min_face_size"] && r.integer(sp["min_face_size"], sk + "min_face_size", ss.min_face_size, 1, 4096) &&
      (ss.min_face_size & (ss.min_face_size - 1)))
    r.error(sp["min_face_size"], sk + "min_face_size", std::to_string(ss.min_face_size) + " is not a power of two");
  if (sp["error_target"]) r.number(sp["error_target"], sk + "error_target", ss.error_target, 1e-4, 0.5);
  if (sp["samples"]) r.integer(sp["samples"], sk + "samples", ss.samples, 1, 65536);
  if (sp["method"]) r.choice(sp["method"], sk + "method", ss.method);
  if (sp["roughness_mapping"]) r.choice(sp["roughness_mapping"], sk + "roughness_mapping", ss.roughness_mapping);
}

// sh_window: none, auto, or a Hann cutoff (a number).
void readShWindow(Reader& r, const YAML::Node& w, const std::string& key, IrradianceSettings& is) {
  double cutoff;
  const std::optional<ShWindow> named = w.IsScalar() ? parseName<ShWindow>(w.Scalar()) : std::nullopt;
  if (named == ShWindow::None || named == ShWindow::Auto) is.sh_window = *named;
  else if (w.IsScalar() && YAML::convert<double>::decode(w, cutoff)) {
    if (r.number(w, key, cutoff, 1.0, 1e4)) {
      is.sh_window = ShWindow::Cutoff;
      is.sh_window_cutoff = cutoff;
    }
  } else
    r.error(w, key, "expected none, auto or a cutoff number (1 to 10000), got " + Reader::describe(w));
}

void readIrradiance(Reader& r, const YAML::Node& ir, const std::string& k, IrradianceSettings& is) {
  const std::string ik = k + ".irradiance.";
  if (ir["cube_size"]) r.integer(ir["cube_size"], ik + "cube_size", is.cube_size, 1, 1024);
  if (ir["sh_window"]) readShWindow(r, ir["sh_window"], ik + "sh_window", is);
  if (ir["sh_max_error"]) r.number(ir["sh_max_error"], ik + "sh_max_error", is.sh_max_error, 0.0, 10.0);
  if (ir["form"]) r.choice(ir["form"], ik + "form", is.form);
}

void readCdf(Reader& r, const YAML::Node& c, const std::string& k, CdfSettings& cs) {
  if (c["width"] && r.integer(c["width"], k + ".cdf.width", cs.width, 2, 16384) && cs.width % 2)
    r.error(c["width"], k + ".cdf.width", std::to_string(cs.width) + " is odd (the grid is width x width/2)");
  if (c["alias"]) r.boolean(c["alias"], k + ".cdf.alias", cs.alias);
  if (c["mis_compensation"]) r.boolean(c["mis_compensation"], k + ".cdf.mis_compensation", cs.mis_compensation);
}

// The product blocks: each false, true, or a map of its settings.
void readProducts(Reader& r, const YAML::Node& jn, const std::string& k, Job& job) {
  if (const YAML::Node sp = jn["specular"];
      sp && r.product(sp, k + ".specular", job.specular, kSpecularKeys) && sp.IsMap())
    readSpecular(r, sp, k, job.specular_settings);
  if (const YAML::Node ir = jn["irradiance"];
      ir && r.product(ir, k + ".irradiance", job.irradiance, kIrradianceKeys) && ir.IsMap())
    readIrradiance(r, ir, k, job.irradiance_settings);
  if (const YAML::Node d = jn["dfg"]; d && r.product(d, k + ".dfg", job.dfg, kDfgKeys) && d.IsMap()) {
    if (d["size"]) r.integer(d["size"], k + ".dfg.size", job.dfg_settings.size, 1, 4096);
    if (d["multiscatter"]) r.boolean(d["multiscatter"], k + ".dfg.multiscatter", job.dfg_settings.multiscatter);
  }
  if (const YAML::Node c = jn["cdf"]; c && r.product(c, k + ".cdf", job.cdf, kCdfKeys) && c.IsMap())
    readCdf(r, c, k, job.cdf_settings);
  if (const YAML::Node g = jn["gltf_light"]) r.product(g, k + ".gltf_light", job.gltf_light, {});
}

// The engines of a job's formats: the chain is baked for their roughness mapping (one per job: entries whose engines
// read their mips by different rules need two jobs), unless the job's specular block names one; an engine whose lod
// rule counts the mips down to 1 x 1 gets the full chain, unless the job says which levels it wants.
void applyEngines(Reader& r, const YAML::Node& jn, const std::string& k, Job& job) {
  const YAML::Node sp = jn["specular"];
  const bool ownMapping = sp && sp.IsMap() && sp["roughness_mapping"];
  const bool ownLevels = sp && sp.IsMap() && (sp["levels"] || sp["min_face_size"]);
  std::optional<size_t> first;
  for (size_t i = 0; i < job.formats.size(); ++i) {
    const EnginePreset p = enginePreset(job.formats[i].engine);
    if (p.full_chain && !ownLevels) job.specular_settings.min_face_size = 1;
    if (job.formats[i].engine == Engine::None || ownMapping) continue;
    if (!first) {
      first = i;
      job.specular_settings.roughness_mapping = p.mapping;
    } else if (!sameRoughness(p.mapping, job.specular_settings.roughness_mapping)) {
      const std::string fk = k + ".formats[" + std::to_string(i) + "]";
      r.error(jn["formats"][i]["engine"], fk + ".engine",
              std::string(name(job.formats[i].engine)) + " reads its mips by the " + name(p.mapping) +
                  " roughness rule, but formats[" + std::to_string(*first) + "]'s " + name(job.formats[*first].engine) +
                  " by the " + name(job.specular_settings.roughness_mapping) +
                  " rule; one job bakes one chain: put them in two jobs (or set specular.roughness_mapping)");
    }
  }
}

// One job (defaults already merged under it); false when it is not a map.
bool readJob(Reader& r, const YAML::Node& jn, const std::string& k, const fs::path& base, std::set<std::string>& names,
             Job& job) {
  if (!r.checkMap(jn, k, kJobKeys)) return false;
  job.line = jn.Mark().line + 1;
  const YAML::Node inputNode = jn["input"];
  const bool glob = inputNode && inputNode.IsScalar() && hasWildcard(inputNode.Scalar());
  readName(r, jn, k, glob, names, job);
  readInput(r, jn, k, base, job.input);
  if (jn["rotation_deg"]) r.number(jn["rotation_deg"], k + ".rotation_deg", job.rotation_deg, -3600, 3600);
  if (const YAML::Node cs = jn["cube_size"]; cs && !(cs.IsScalar() && cs.Scalar() == "auto")) {
    if (r.integer(cs, k + ".cube_size", job.cube_size, 1, kMaxCubeSize) && (job.cube_size & (job.cube_size - 1)))
      r.error(cs, k + ".cube_size", std::to_string(job.cube_size) + " is not a power of two (or auto)");
  }
  readProducts(r, jn, k, job);
  job.formats = {OutputFormat{}};
  if (jn["formats"]) readFormats(r, jn["formats"], k + ".formats", job.formats);
  if (jn["formats"]) applyEngines(r, jn, k, job);
  return true;
}

// One job per file the glob matches (in its last component), named after the file, sorted.
void expandGlob(Reader& r, const YAML::Node& inputNode, const std::string& k, const Job& job, std::vector<Job>& out) {
  const fs::path pat(job.input.path);
  std::vector<fs::path> matches;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(pat.parent_path(), ec))
    if (e.is_regular_file() && fnmatch(pat.filename().c_str(), e.path().filename().c_str(), 0) == 0)
      matches.push_back(e.path());
  std::sort(matches.begin(), matches.end());
  if (matches.empty()) r.error(inputNode, k + ".input", "no file matches " + job.input.path);
  for (const fs::path& m : matches) {
    Job g = job;
    g.generated = true;
    g.input.path = m.string();
    std::string stem = m.stem().string();
    for (char& c : stem)
      if (!std::isalnum((unsigned char)c) && c != '_' && c != '.' && c != '-') c = '_';
    g.name = job.name.empty() ? stem : job.name + "-" + stem;
    out.push_back(g);
  }
}

// include: other job files whose jobs join this one's (their output_dir and device are not used).
std::vector<Job> readIncludes(Reader& r, const YAML::Node& inc, const fs::path& base,
                              std::vector<SchemaError>& errors) {
  std::vector<Job> included;
  if (!inc.IsSequence()) {
    r.error(inc, "include", "expected a list of job files");
    return included;
  }
  if (!r.bounded(inc, "include", kMaxJobFileList.include)) return included;
  // Depth and the files read in all, per top-level parse: a file that includes itself twice would otherwise read
  // 2^depth files.
  static thread_local int depth = 0;
  static thread_local size_t filesRead = 0;
  if (depth == 0) filesRead = 0;
  for (size_t i = 0; i < inc.size(); ++i) {
    std::string rel;
    const std::string key = "include[" + std::to_string(i) + "]";
    if (!r.string(inc[i], key, rel)) continue;
    const fs::path ip = (base / rel).lexically_normal();
    if (depth >= kMaxIncludeDepth) {
      r.error(inc[i], key, "includes nest deeper than " + std::to_string(kMaxIncludeDepth) + " (a cycle?)");
      continue;
    }
    if (++filesRead > kMaxIncludedFiles) {
      r.error(inc[i], key, "more than " + std::to_string(kMaxIncludedFiles) + " included files in all (a cycle?)");
      break;
    }
    ++depth;
    ParsedJobFile sub = parseJobFile(ip.string());
    --depth;
    for (auto& e : sub.errors) errors.push_back(e);
    for (auto& j : sub.file.jobs) included.push_back(j);
  }
  return included;
}

// The YAML document, or nothing (and the error) when it does not parse or is not a map.
std::optional<YAML::Node> loadRoot(Reader& r, const std::string& text, const std::string& path,
                                   std::vector<SchemaError>& errors) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    errors.push_back({path, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax: " + e.msg});
    return std::nullopt;
  }
  if (!root.IsMap()) {
    r.error(root, "", "expected a map with a 'jobs' list at the top level");
    return std::nullopt;
  }
  return root;
}

// The jobs list, each job read with defaults merged under it; globs expand into a job per file.
void readJobs(Reader& r, const YAML::Node& jobs, const YAML::Node& defaults, const fs::path& base,
              std::set<std::string>& names, std::vector<Job>& out) {
  for (size_t i = 0; jobs && i < jobs.size(); ++i) {
    const YAML::Node jn = mergeUnder(defaults, jobs[i]);
    const std::string k = "jobs[" + std::to_string(i) + "]";
    Job job;
    if (!readJob(r, jn, k, base, names, job)) continue;
    if (hasWildcard(job.input.path) && !job.input.is_procedural) expandGlob(r, jn["input"], k, job, out);
    else out.push_back(job);
  }
}

}  // namespace

ParsedJobFile parseJobText(const std::string& text, const std::string& path) {
  ParsedJobFile result;
  result.file.path = path;
  Reader r(path, result.errors);
  const std::optional<YAML::Node> parsed = loadRoot(r, text, path, result.errors);
  if (!parsed) return result;
  const YAML::Node& root = *parsed;
  r.checkMap(root, "", kTopKeys);
  const fs::path base = fs::absolute(fs::path(path)).parent_path();
  std::string outDir = "out";
  if (root["output_dir"]) r.string(root["output_dir"], "output_dir", outDir);
  result.file.output_dir = (base / outDir).lexically_normal().string();
  if (root["device"]) r.string(root["device"], "device", result.file.device);

  const YAML::Node defaults = root["defaults"];
  if (defaults && !defaults.IsMap()) r.error(defaults, "defaults", "expected a map of job keys merged into every job");
  std::vector<Job> included;
  if (const YAML::Node inc = root["include"]; inc) included = readIncludes(r, inc, base, result.errors);
  const YAML::Node jobs = root["jobs"];
  if (!jobs && included.empty()) {
    r.error(root, "jobs", "missing: a job file needs a 'jobs' list (or an include)");
    return result;
  }
  if (jobs && (!jobs.IsSequence() || jobs.size() == 0)) {
    r.error(jobs, "jobs", "expected a non-empty list of jobs");
    return result;
  }
  if (jobs && !r.bounded(jobs, "jobs", kMaxJobFileList.jobs)) return result;
  std::set<std::string> names;
  readJobs(r, jobs, defaults, base, names, result.file.jobs);
  for (Job& j : included) {
    j.generated = true;
    result.file.jobs.push_back(j);
  }
  // Names made from globs and brought in by include must be unique too.
  for (const Job& j : result.file.jobs)
    if (j.generated && !names.insert(j.name).second)
      result.errors.push_back({path, j.line, 0, "jobs", "duplicate job name '" + j.name + "' (from a glob or an include)"});
  return result;
}

ParsedJobFile parseJobFile(const std::string& path) {
  std::string text;
  ParsedJobFile r;
  r.file.path = path;
  std::error_code ec;
  if (const auto bytes = fs::file_size(path, ec); !ec && bytes > kMaxJobFileBytes) {
    r.errors.push_back({path, 0, 0, "", "a job file of " + std::to_string(bytes) + " bytes, over the limit of " +
                                            std::to_string(kMaxJobFileBytes) + "; nothing was read"});
    return r;
  }
  try {
    text = readFileBytes(path);
  } catch (const std::exception&) {
    r.errors.push_back({path, 0, 0, "", "cannot read the job file: " + unreadableReason(path)});
    return r;
  }
  return parseJobText(text, path);
}

}  // namespace envbake
