// THREE.Zlib for three.js r111's EXRLoader, which inflates ZIP and ZIPS blocks with zlib.js's Zlib.Inflate (not
// packaged by Debian): here pako's inflate (Debian's node-pako).
//
// OpenEXR stores a block uncompressed when compressing would not make it smaller (the block's data size then equals
// its raw size); a small level's faces often are. EXRLoader r111 does not check for that and inflates every block,
// then undoes ZIP's predictor and byte interleave. For a block that is not zlib data, this shim hands back the raw
// bytes with that predictor and interleave applied, so EXRLoader's undoing of them yields the raw bytes again:
//   interleave: t = r[0], r[2], r[4], ... then r[1], r[3], ...;  predictor: d[0] = t[0], d[i] = t[i] - t[i-1] + 128.
"use strict";

THREE.Zlib = {
  Inflate: function (data) {
    this.decompress = function () {
      const zlibHeader = data.length >= 2 && (data[0] & 0x0f) === 8 && ((data[0] << 8) | data[1]) % 31 === 0;
      if (zlibHeader) {
        try { return pako.inflate(data); } catch (e) { /* raw bytes that happened to look like a header */ }
      }
      const n = data.length, t = new Uint8Array(n), half = (n + 1) >> 1;
      for (let i = 0; i < n; ++i) t[(i & 1) ? half + (i >> 1) : i >> 1] = data[i];
      const d = new Uint8Array(n);
      for (let i = 0; i < n; ++i) d[i] = i === 0 ? t[0] : (t[i] - t[i - 1] + 128) & 0xff;
      return d;
    };
  },
};
