// Cube-map image layouts, exact to the texel, and cube -> equirect resampling.
//
// Our cube (cube_map.h, docs/conventions.md) is the OpenGL / KTX / DirectX cube: faces +X, -X, +Y, -Y, +Z, -Z,
// each N x N, row 0 at the top; texel (i, j), a = 2(i+0.5)/N - 1, b = 2(j+0.5)/N - 1, direction
//   +X (1, -b, -a)   -X (-1, -b, a)   +Y (a, 1, b)   -Y (a, -1, -b)   +Z (a, -b, 1)   -Z (-a, -b, -1).
// A layout image is W x H linear RGB, row 0 at the top; a cell (c, r) is the N x N block whose top-left pixel is
// (c N, r N). A cell's pixel (x, y) (x to the right, y down, inside the cell) holds our texel (i, j) of its face:
//
//   layout            image     cells (column, row)                                  pixel (x, y) of the cell
//   ----------------  --------  ---------------------------------------------------  ----------------------------
//   HorizontalCross   4N x 3N   +Y (1,0)                                             every face: (i, j)
//                               -X (0,1)  +Z (1,1)  +X (2,1)  -Z (3,1)
//                               -Y (1,2)
//   VerticalCross     3N x 4N   +Y (1,0)                                             every face (i, j), except
//                               -X (0,1)  +Z (1,1)  +X (2,1)                         -Z: (N-1-i, N-1-j), i.e. -Z
//                               -Y (1,2)                                             turned 180 degrees
//                               -Z (1,3)
//   ExrCubeStrip      N x 6N    +X (0,0) -X (0,1) +Y (0,2) -Y (0,3) +Z (0,4) -Z (0,5)  +X, -X, +Z, -Z: (N-1-i, j)
//   VerticalStrip     N x 6N    the same as ExrCubeStrip                             (mirrored left-right);
//                                                                                    +Y, -Y: (i, N-1-j) (mirrored
//                                                                                    top-bottom)
//   HorizontalStrip   6N x N    +X (0,0) -X (1,0) +Y (2,0) -Y (3,0) +Z (4,0) -Z (5,0)  every face: (i, j)
//   (faces            six N x N images in our orientation: the CubeMap's own faces, no layout needed)
//
// Sources.
// * OpenEXR envmap = cube: OpenEXR src/lib/OpenEXR/ImfEnvmap.cpp, namespace CubeMap. sizeOfFace = min(width,
//   height / 6); dataWindowForFace puts face f (CUBEFACE_POS_X .. CUBEFACE_NEG_Z = our order) at rows f*sof ..
//   f*sof + sof - 1 (y grows downward: data-window row min.y is the image's top row). pixelPosition(face, dw, pif)
//   maps OpenEXR's in-face position pif to the pixel: +X (pif.y, max.y - pif.x), -X (max.x - pif.y, max.y - pif.x),
//   +Y (pif.x, max.y - pif.y), -Y (pif.x, pif.y), +Z (max.x - pif.x, max.y - pif.y), -Z (pif.x, max.y - pif.y)
//   (relative to the face's data window); direction(face, dw, pif) with p = 2 pif / (sof - 1) - 1 is +X (1, p.x,
//   p.y), -X (-1, p.x, p.y), +Y (p.x, 1, p.y), -Y (p.x, -1, p.y), +Z (p.x, p.y, 1), -Z (p.x, p.y, -1).
//   OpenEXR's world frame is ours: LatLongMap::direction is (sin(lon) cos(lat), sin(lat), cos(lon) cos(lat)) with
//   +Y at the top, +Z at the centre column and +X a quarter width in from the left, which is docs/conventions.md's
//   u_ours = u_exr + 0.25 with the same axes. Composing the two for the pixel (x, y) of face f's block, with
//   s(t) = 2t/(N-1) - 1 = -s(N-1-t), gives +X (1, -s(y), s(x)), -X (-1, -s(y), -s(x)), +Y (s(x), 1, -s(y)),
//   -Y (s(x), -1, s(y)), +Z (-s(x), -s(y), 1), -Z (s(x), -s(y), -1); matched with our table this is the pixel ->
//   texel map in the table above. Seen from inside the cube an OpenEXR face is the unmirrored view (on +Z, +X is
//   on the left), whereas the OpenGL face is the mirror image, hence the flips.
//   OpenEXR places pixel centres edge to edge of the face (s(0) = -1, s(N-1) = +1), we place texel edges there;
//   OpenEXR's direction of pixel p always lies inside our texel p (2p/(N-1) - 1 is in [2p/N - 1, 2(p+1)/N - 1]),
//   so the mapping is a permutation of texels, and the directions agree to within half a texel.
//   ../shared/hdri/StageEnvCube.exr (openexr-images, 256 x 1536) is laid out this way; VerticalStrip is its name
//   for a 1:6 image without the envmap attribute. Note: cmft's own "vstrip" output (imageStripFromCubemap) stacks
//   the faces unflipped, in our orientation; that is not this layout.
// * Crosses: cmft src/cmft/image.cpp imageCubemapFromCross / imageCrossFromCubemap (faceOffsets tables: the cells
//   above; the vertical cross's -Z gets imageTransform(IMAGE_FACE_NEGATIVEZ | IMAGE_OP_FLIP_X | IMAGE_OP_FLIP_Y)),
//   with cmft's face basis src/cmft/cubemaputils.h s_faceUvVectors (+X u -> -z, v -> -y; -X u -> +z, v -> -y;
//   +Y u -> +x, v -> +z; -Y u -> +x, v -> -z; +Z u -> +x, v -> -y; -Z u -> -x, v -> -y), which is exactly our
//   table. Filament's cmgen agrees: libs/ibl/src/CubemapUtils.cpp CubemapUtils::setFaceFromCross (same cells,
//   the vertical cross's NZ at (dim, 3 dim) with Image::FLIP_XY) and libs/ibl/src/Cubemap.cpp getAddressFor
//   (our face basis). HDR Shop's crosses are described the same way (HDR Shop itself was not checked).
// * Strips: cmft imageCubemapFromStrip / imageStripFromCubemap (faces +X .. -Z side by side, unflipped).
#pragma once
#include <string>
#include <vector>

#include "core/cube_map.h"
#include "core/equirect_image.h"

namespace envbake {

enum class CubeLayout {
  HorizontalCross,  // 4:3, cmft / cmgen / HDR Shop, our orientation
  VerticalCross,    // 3:4, as the horizontal cross with -Z below -Y turned 180 degrees
  ExrCubeStrip,     // OpenEXR envmap=cube: 1:6, faces +X .. -Z top to bottom, OpenEXR orientation
  VerticalStrip,    // 1:6 in OpenEXR's face order AND orientation: the same as ExrCubeStrip (StageEnvCube.exr)
  HorizontalStrip,  // 6:1, faces +X .. -Z left to right, our orientation
};

// Image <-> cube. The image is linear RGB floats, row 0 at the top, width x height x 3.
// Throws std::runtime_error when the size does not fit the layout (the message says what size it expects).
CubeMap cubeFromLayout(const std::vector<float>& rgb, int width, int height, CubeLayout layout);
// Unused cells are black.
std::vector<float> layoutFromCube(const CubeMap& cube, CubeLayout layout, int* width, int* height);

// Detects from the aspect ratio (exact, with whole faces): 4:3 horizontal cross, 3:4 vertical cross, 1:6 vertical
// strip, 6:1 horizontal strip; false otherwise (a 2:1 equirect is not handled here).
bool cubeLayoutFromAspect(int width, int height, CubeLayout* out);
// "horizontal-cross", "vertical-cross", "exr-cube", "vertical-strip", "horizontal-strip".
std::string cubeLayoutName(CubeLayout layout);

// Cube -> equirect in our convention, width x width/2 (width even, >= 2): each equirect texel is the
// solid-angle-weighted mean (weights sin theta) of a 4 x 4 stratified set of points in it (stratum centres), each
// reading the cube texel it falls in (nearest). yaw_deg of the result is 0. Feeds cube inputs to the equirect
// pipeline.
EquirectImage cubeToEquirect(const CubeMap& cube, int width);

}  // namespace envbake
