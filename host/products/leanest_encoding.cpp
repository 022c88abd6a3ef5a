#include "products/leanest_encoding.h"

#include <Imath/half.h>

#include <algorithm>
#include <cmath>

#include "core/conventions.h"
#include "core/parallel_for.h"
#include "io/exr_codec.h"
#include "io/exr_writer.h"
#include "io/ldr_encoding.h"
#include "io/png_codec.h"
#include "products/container_files.h"
#include "products/storage_error.h"

namespace envbake {

using json = nlohmann::ordered_json;

namespace {

struct Trial {
  StoredEncoding encoding;
  size_t bytes = 0;
  double worst = 0;  // the worst level's storage relRMSE
};

LdrPreset presetOf(StoredEncoding e) { return ldrPreset(e == StoredEncoding::Rgbd ? PngPreset::Babylon : PngPreset::Karis); }

bool isPngEncoding(StoredEncoding e) { return e == StoredEncoding::Rgbm || e == StoredEncoding::Rgbd; }

// One face stored in e: its file's bytes, and its texels as they decode.
size_t storeFace(StoredEncoding e, const float* rgb, int n, float* decoded) {
  const size_t texels = size_t(n) * n;
  if (isPngEncoding(e)) {
    const LdrPreset p = presetOf(e);
    const LdrEncoded enc = encodeLdr(rgb, texels, p);
    decodeLdr(enc.rgba.data(), texels, p, decoded);
    return encodePng("format: auto", n, n, 4, 8, enc.rgba.data()).size();
  }
  std::vector<float> kept(rgb, rgb + texels * 3);
  if (e == StoredEncoding::Half)
    for (float& v : kept) v = float(Imath::half(std::min(v, kHalfMax)));
  std::copy(kept.begin(), kept.end(), decoded);
  ExrImageView view;
  view.width = view.height = n, view.names = {"R", "G", "B"}, view.data = kept.data();
  view.sample = e == StoredEncoding::Half ? ExrSample::Half : ExrSample::Float;
  return encodeExr("format: auto", view).size();
}

// Every level stored in e, its faces on every hardware thread.
Trial tryEncoding(StoredEncoding e, const std::vector<const CubeMap*>& levels) {
  Trial t{e};
  for (const CubeMap* c : levels) {
    CubeMap stored(c->size);
    std::vector<size_t> bytes(6);
    parallelFor(6, [&](size_t face) { bytes[face] = storeFace(e, c->at(int(face), 0, 0), c->size, stored.at(int(face), 0, 0)); });
    for (size_t b : bytes) t.bytes += b;
    t.worst = std::max(t.worst, storageError(stored, *c).rel_rmse);
  }
  return t;
}

// The trials by bytes; the first within the limit, else the smallest error.
StoredEncoding leanest(std::vector<Trial>& trials, double limit) {
  std::stable_sort(trials.begin(), trials.end(), [](const Trial& a, const Trial& b) { return a.bytes < b.bytes; });
  for (const Trial& t : trials)
    if (t.worst <= limit) return t.encoding;
  return std::min_element(trials.begin(), trials.end(), [](const Trial& a, const Trial& b) { return a.worst < b.worst; })
      ->encoding;
}

}  // namespace

OutputFormat formatOfEncoding(const OutputFormat& autoEntry, StoredEncoding e) {
  OutputFormat f;
  f.path = autoEntry.path, f.frame = autoEntry.frame;
  if (isPngEncoding(e)) {
    f.format = ImageFormat::Png;
    f.encoding = e == StoredEncoding::Rgbd ? LdrEncoding::Rgbd : LdrEncoding::Rgbm;
  } else {
    f.format = ImageFormat::Exr;
    f.exr.pixel = e == StoredEncoding::Half ? ExrPixel::Half : ExrPixel::Float;
  }
  return f;
}

std::vector<OutputFormat> chooseLeanestEncodings(const std::vector<OutputFormat>& formats,
                                                 const std::vector<const CubeMap*>& levels, double errorTarget,
                                                 json& choices) {
  std::vector<OutputFormat> out;
  const double limit = kPixelErrorShare * errorTarget;
  for (const OutputFormat& f : formats) {
    if (f.auto_among.empty() || levels.empty()) {
      out.push_back(f);
      continue;
    }
    // Float is encoded only when nothing leaner meets the limit: it keeps every bit of half and compresses to more
    // bytes than any other (937 kB against half's 65 kB on an overcast sky's chain), and its encoding is the slowest.
    std::vector<Trial> trials;
    for (StoredEncoding e : f.auto_among)
      if (e != StoredEncoding::Float) trials.push_back(tryEncoding(e, levels));
    const bool floatAllowed =
        std::find(f.auto_among.begin(), f.auto_among.end(), StoredEncoding::Float) != f.auto_among.end();
    const bool leanerMeets = std::any_of(trials.begin(), trials.end(), [&](const Trial& t) { return t.worst <= limit; });
    if (floatAllowed && !leanerMeets) trials.push_back(tryEncoding(StoredEncoding::Float, levels));
    const StoredEncoding chosen = leanest(trials, limit);
    json record{{"requested", "auto"}, {"among", json::array()}, {"error_limit", limit},
                {"share_of_target", kPixelErrorShare}, {"trials", json::array()}, {"chosen", name(chosen)},
                {"rule", "the fewest bytes whose worst level, decoded, is within error_limit (luminance relRMSE "
                         "against the floats; host/products/leanest_encoding.h)"}};
    for (StoredEncoding e : f.auto_among) record["among"].push_back(name(e));
    for (const Trial& t : trials)
      record["trials"].push_back({{"encoding", name(t.encoding)}, {"bytes", t.bytes}, {"worst_level_rel_rmse", t.worst}});
    choices.push_back(record);
    out.push_back(formatOfEncoding(f, chosen));
  }
  return out;
}

}  // namespace envbake
