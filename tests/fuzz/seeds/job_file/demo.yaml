# The demo bake: a procedural sunny sky, so it needs no input file.
# scripts/bake configs/demo.yaml writes out/demo/ (output_dir is relative to this file; envbake bake --out DIR
# writes DIR/demo/ instead).
output_dir: ../out
device: auto
jobs:
  - name: demo
    input:
      procedural: sky
      width: 1024
      sun_elevation_deg: 35
      sun_azimuth_deg: 60
      sun_diameter_deg: 0.53
      sun_radiance: [52000, 50000, 47000]
    cube_size: 256
    formats:
      - {format: exr, pixel: half, compression: zip, layout: faces}
