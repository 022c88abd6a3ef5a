// envbake view: the faces and levels of a KTX2 or DDS cube map with half or float RGBA texels, for upload as a WebGL2
// cube texture (three.js r111 has no loader for either). Only what envbake's engine presets write with those pixels
// is read: no supercompression, no block compression, no shared-exponent or packed-float formats. Anything else is
// refused with a message, and the viewer lists the file without drawing it.
//
// KTX 2.0 (ktxspec "File Structure"): identifier (12 bytes); vkFormat, typeSize, pixelWidth, pixelHeight,
//   pixelDepth, layerCount, faceCount, levelCount, supercompressionScheme (uint32 each); the index (dfd, kvd: uint32
//   offset and length; sgd: uint64 offset and length); from byte 80 the level index, level 0 first, each level's
//   byteOffset, byteLength, uncompressedByteLength (uint64). A level holds its faces +X, -X, +Y, -Y, +Z, -Z one
//   after another, each tightly packed, top row first. vkFormat 97 is R16G16B16A16_SFLOAT, 109 R32G32B32A32_SFLOAT.
// DDS (Microsoft "DDS file layout"): "DDS ", DDS_HEADER (124 bytes: dwHeight at 12, dwWidth at 16, dwMipMapCount
//   at 28, ddspf.dwFourCC at 84, dwCaps2 at 112), DDS_HEADER_DXT10 (20 bytes: dxgiFormat first) when the FourCC is
//   "DX10", then the data face-major: each face with all its levels, largest first. DXGI_FORMAT 10 is
//   R16G16B16A16_FLOAT, 2 R32G32B32A32_FLOAT.
"use strict";

const EnvbakeContainers = (function () {
  const KTX2_FORMATS = { 97: "half", 109: "float" };
  const DXGI_FORMATS = { 10: "half", 2: "float" };
  const DDSCAPS2_CUBEMAP = 0x200;

  function bytesPerTexel(pixel) { return pixel === "half" ? 8 : 16; }

  // One w x h face of `pixel` texels at `offset` of the buffer, as the typed array a DataTexture takes.
  function faceData(buffer, offset, w, h, pixel) {
    const count = w * h * 4;
    if (offset + count * (pixel === "half" ? 2 : 4) > buffer.byteLength) throw new Error("a level runs past the end of the file");
    return pixel === "half" ? new Uint16Array(buffer.slice(offset, offset + count * 2))
                            : new Float32Array(buffer.slice(offset, offset + count * 4));
  }

  function parseKtx2(buffer) {
    const v = new DataView(buffer);
    const id = new Uint8Array(buffer, 0, 12);
    if (id[1] !== 0x4b || id[2] !== 0x54 || id[3] !== 0x58) throw new Error("not a KTX2 file");
    const vkFormat = v.getUint32(12, true), w = v.getUint32(20, true), faces = v.getUint32(36, true);
    const levelCount = Math.max(v.getUint32(40, true), 1), scheme = v.getUint32(44, true);
    const pixel = KTX2_FORMATS[vkFormat];
    if (!pixel) throw new Error("vkFormat " + vkFormat + " is not half or float RGBA");
    if (scheme !== 0) throw new Error("supercompression scheme " + scheme + " is not read here");
    if (faces !== 6) throw new Error("not a cube map (" + faces + " faces)");
    const levels = [];
    for (let k = 0; k < levelCount; ++k) {
      const offset = Number(v.getBigUint64(80 + 24 * k, true)), n = Math.max(w >> k, 1), size = n * n * bytesPerTexel(pixel);
      const level = [];
      for (let f = 0; f < 6; ++f) level.push({ width: n, height: n, data: faceData(buffer, offset + f * size, n, n, pixel) });
      levels.push(level);
    }
    return { pixel: pixel, levels: levels };
  }

  function parseDds(buffer) {
    const v = new DataView(buffer);
    if (v.getUint32(0, true) !== 0x20534444) throw new Error("not a DDS file");
    const h = v.getUint32(12, true), w = v.getUint32(16, true), levelCount = Math.max(v.getUint32(28, true), 1);
    const fourCC = v.getUint32(84, true), caps2 = v.getUint32(112, true);
    if (fourCC !== 0x30315844) throw new Error("no DX10 header");
    const pixel = DXGI_FORMATS[v.getUint32(128, true)];
    if (!pixel) throw new Error("DXGI format " + v.getUint32(128, true) + " is not half or float RGBA");
    if (!(caps2 & DDSCAPS2_CUBEMAP) || w !== h) throw new Error("not a cube map");
    const levels = [];
    for (let k = 0; k < levelCount; ++k) levels.push([]);
    let offset = 148;
    for (let f = 0; f < 6; ++f)
      for (let k = 0; k < levelCount; ++k) {
        const n = Math.max(w >> k, 1);
        levels[k].push({ width: n, height: n, data: faceData(buffer, offset, n, n, pixel) });
        offset += n * n * bytesPerTexel(pixel);
      }
    return { pixel: pixel, levels: levels };
  }

  // {pixel: "half" | "float", levels: [[6 faces of {width, height, data}], ...]}; throws Error saying what is not read.
  function parseCube(buffer, format) { return format === "ktx2" ? parseKtx2(buffer) : parseDds(buffer); }

  return { parseCube };
})();
