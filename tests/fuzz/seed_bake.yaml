# The bake whose outputs seed the fuzz corpora (scripts/fuzz): every file kind envbake reads back, small.
# Its maps are read as inputs (map_loader), its manifest, cdf.bin, KTX2, DDS and .env by their readers.
output_dir: seed_bake
jobs:
  - name: seeds
    input: {procedural: sky, width: 64, sun_elevation_deg: 30}
    cube_size: 8
    specular: {min_face_size: 2}
    irradiance: {cube_size: 4}
    cdf: {width: 32, alias: true}
    formats:
      - {format: exr, pixel: half, layout: equirect}
      - {format: exr, pixel: float, compression: none, layout: strip}
      - {format: png, preset: karis, layout: equirect}
      - {format: hdr, layout: equirect}
      - {format: ktx2, pixel: bc6h}
      - {format: ktx2, pixel: half, supercompression: zstd, path: "{product}_half.{ext}"}
      - {format: dds, pixel: b10g11r11}
      - {format: env}
