// The closed choices of a job file, as enums. Each has one spelling, the one job files and manifests use:
// name(e) prints it, and parseName<E> (for the schema, host/batch/job_schema.cpp, and for reading manifests back) reads it.
// EnumNames<E>::entries lists every value with its name, in the order error messages list them.
#pragma once
#include <array>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace envbake {

// Ktx2, Dds: GPU containers, one file per product with every level and face (host/io/gpu_texture.h). Env: Babylon.js's
// .env (the engine: babylon preset).
enum class ImageFormat { Exr, Png, Hdr, Ktx2, Dds, Env };
enum class Supercompression { None, Zstd };  // KTX2's supercompressionScheme 0 and 2
// The engines a formats entry may name (host/batch/engine_presets.h); None (written "") names none.
enum class Engine { None, Filament, Gltf, Bevy, Babylon, Unity, Unreal, Three };
// How an engine's lookup direction relates to envbake's world (host/io/cube_orientation.h): it samples its cube at the
// world direction with x or z negated.
enum class CubeFrame { Envbake, XMirrored, ZMirrored };
enum class ExrPixel { Half, Float };
enum class ExrCompression { None, Rle, Zips, Zip, Piz, Pxr24, B44, B44a, Dwaa, Dwab };  // OpenEXR's own names
enum class OutputLayout { Faces, Strip, Equirect };
enum class LdrEncoding { Rgbm, Rgbd };
// The encodings `format: auto` chooses among for a cube product's image files (host/products/leanest_encoding.h):
// RGBM or RGBD PNG at their presets (Karis, Babylon), half or float OpenEXR.
enum class StoredEncoding { Rgbm, Rgbd, Half, Float };
// The PNG preset of a job (host/io/ldr_encoding.h); ByEncoding (written "") picks karis for RGBM and babylon for RGBD.
enum class PngPreset { ByEncoding, Karis, Three, Three16, PlayCanvas, Filament, Babylon, Custom };
enum class InputLayout { Auto, Equirect, Cross, Strip, Faces };
enum class ProceduralKind { Sky, Constant, Point };
enum class SpecularMethod { Auto, Fis, Quadrature };
// Cutoff: a Hann window at IrradianceSettings::sh_window_cutoff (written as a number in job files).
enum class ShWindow { None, Auto, Cutoff };
// Which files hold the irradiance: both (the cube and sh9.txt), SH9 alone, the cube alone, or auto: SH9 alone when its
// measured error against the cube is within the job's error_target, else the cube alone.
enum class IrradianceForm { Both, Auto, Sh9, Cube };

template <class E>
using EnumEntry = std::pair<E, const char*>;
template <class E>
struct EnumNames;

template <>
struct EnumNames<ImageFormat> {
  using F = ImageFormat;
  static constexpr std::array<EnumEntry<F>, 6> entries{
      {{F::Exr, "exr"}, {F::Png, "png"}, {F::Hdr, "hdr"}, {F::Ktx2, "ktx2"}, {F::Dds, "dds"}, {F::Env, "env"}}};
};
template <>
struct EnumNames<Supercompression> {
  static constexpr std::array<EnumEntry<Supercompression>, 2> entries{
      {{Supercompression::None, "none"}, {Supercompression::Zstd, "zstd"}}};
};
template <>
struct EnumNames<Engine> {
  using E = Engine;
  static constexpr std::array<EnumEntry<E>, 8> entries{{{E::None, ""},
                                                        {E::Filament, "filament"},
                                                        {E::Gltf, "gltf"},
                                                        {E::Bevy, "bevy"},
                                                        {E::Babylon, "babylon"},
                                                        {E::Unity, "unity"},
                                                        {E::Unreal, "unreal"},
                                                        {E::Three, "three"}}};
};
template <>
struct EnumNames<CubeFrame> {
  static constexpr std::array<EnumEntry<CubeFrame>, 3> entries{
      {{CubeFrame::Envbake, "envbake"}, {CubeFrame::XMirrored, "x_mirrored"}, {CubeFrame::ZMirrored, "z_mirrored"}}};
};
template <>
struct EnumNames<ExrPixel> {
  static constexpr std::array<EnumEntry<ExrPixel>, 2> entries{{{ExrPixel::Half, "half"}, {ExrPixel::Float, "float"}}};
};
template <>
struct EnumNames<ExrCompression> {
  using C = ExrCompression;
  static constexpr std::array<EnumEntry<C>, 10> entries{{{C::None, "none"},
                                                         {C::Rle, "rle"},
                                                         {C::Zips, "zips"},
                                                         {C::Zip, "zip"},
                                                         {C::Piz, "piz"},
                                                         {C::Pxr24, "pxr24"},
                                                         {C::B44, "b44"},
                                                         {C::B44a, "b44a"},
                                                         {C::Dwaa, "dwaa"},
                                                         {C::Dwab, "dwab"}}};
};
template <>
struct EnumNames<OutputLayout> {
  static constexpr std::array<EnumEntry<OutputLayout>, 3> entries{
      {{OutputLayout::Faces, "faces"}, {OutputLayout::Strip, "strip"}, {OutputLayout::Equirect, "equirect"}}};
};
template <>
struct EnumNames<StoredEncoding> {
  using E = StoredEncoding;
  static constexpr std::array<EnumEntry<E>, 4> entries{
      {{E::Rgbm, "rgbm"}, {E::Rgbd, "rgbd"}, {E::Half, "half"}, {E::Float, "float"}}};
};
template <>
struct EnumNames<LdrEncoding> {
  static constexpr std::array<EnumEntry<LdrEncoding>, 2> entries{
      {{LdrEncoding::Rgbm, "rgbm"}, {LdrEncoding::Rgbd, "rgbd"}}};
};
template <>
struct EnumNames<PngPreset> {
  using P = PngPreset;
  static constexpr std::array<EnumEntry<P>, 8> entries{{{P::ByEncoding, ""},
                                                        {P::Karis, "karis"},
                                                        {P::Three, "three"},
                                                        {P::Three16, "three16"},
                                                        {P::PlayCanvas, "playcanvas"},
                                                        {P::Filament, "filament"},
                                                        {P::Babylon, "babylon"},
                                                        {P::Custom, "custom"}}};
};
template <>
struct EnumNames<InputLayout> {
  using L = InputLayout;
  static constexpr std::array<EnumEntry<L>, 5> entries{
      {{L::Auto, "auto"}, {L::Equirect, "equirect"}, {L::Cross, "cross"}, {L::Strip, "strip"}, {L::Faces, "faces"}}};
};
template <>
struct EnumNames<ProceduralKind> {
  static constexpr std::array<EnumEntry<ProceduralKind>, 3> entries{
      {{ProceduralKind::Sky, "sky"}, {ProceduralKind::Constant, "constant"}, {ProceduralKind::Point, "point"}}};
};
template <>
struct EnumNames<SpecularMethod> {
  static constexpr std::array<EnumEntry<SpecularMethod>, 3> entries{
      {{SpecularMethod::Auto, "auto"}, {SpecularMethod::Fis, "fis"}, {SpecularMethod::Quadrature, "quadrature"}}};
};
template <>
struct EnumNames<ShWindow> {
  static constexpr std::array<EnumEntry<ShWindow>, 3> entries{
      {{ShWindow::None, "none"}, {ShWindow::Auto, "auto"}, {ShWindow::Cutoff, "cutoff"}}};
};

template <>
struct EnumNames<IrradianceForm> {
  using F = IrradianceForm;
  static constexpr std::array<EnumEntry<F>, 4> entries{
      {{F::Both, "both"}, {F::Auto, "auto"}, {F::Sh9, "sh9"}, {F::Cube, "cube"}}};
};

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires { EnumNames<E>::entries; };

// The value's spelling in job files and manifests.
template <NamedEnum E>
constexpr const char* name(E e) {
  for (const auto& [v, n] : EnumNames<E>::entries)
    if (v == e) return n;
  return "?";
}

// Every value of E, in EnumNames order.
template <NamedEnum E>
std::vector<E> allValues() {
  std::vector<E> v;
  for (const auto& [e, n] : EnumNames<E>::entries) v.push_back(e);
  return v;
}

// The value spelt s, or nothing when no value of E is.
template <NamedEnum E>
constexpr std::optional<E> parseName(std::string_view s) {
  for (const auto& [v, n] : EnumNames<E>::entries)
    if (s == n) return v;
  return std::nullopt;
}

}  // namespace envbake
