// Deliberately broken copies of a finished bake, each one fault an engine integration makes: the browser test
// proves that its comparison fails on every one of them.
#pragma once
#include <filesystem>

namespace envbake::test {

// A copy of `good` at `to`, with every level's +X and -X files swapped.
void swapFacesX(const std::filesystem::path& good, const std::filesystem::path& to, const char* ext);
// A copy with every level's +Y face flipped upside down (EXR faces).
void flipFaceY(const std::filesystem::path& good, const std::filesystem::path& to);
// A copy whose level 1 holds level 2 (each texel doubled to level 1's size): a chain read one level off (EXR).
void levelOffByOne(const std::filesystem::path& good, const std::filesystem::path& to);
// A copy whose manifest states gamma 1 for the PNG faces' RGBM decode: a decode formula that is wrong.
void wrongDecodeGamma(const std::filesystem::path& good, const std::filesystem::path& to);

}  // namespace envbake::test
