# format: auto across encodings (docs/accuracy.md "Sized to the scene"): build/envbake bake bench/results/format_auto.yaml
output_dir: ../../out/format_auto
defaults:
  formats: [{format: auto}]
jobs:
  - {name: overcast_1k, input: {procedural: sky, width: 1024, sun_radiance: [0, 0, 0], zenith: [0.6, 0.62, 0.66], horizon: [1, 1, 1], ground: [1, 1, 1]}}
  - {name: overcast_sun_1k, input: {procedural: sky, width: 1024, sun_radiance: [50000, 50000, 50000], zenith: [0.6, 0.62, 0.66], horizon: [1, 1, 1], ground: [1, 1, 1]}}
  - {name: sun_1e3, input: {procedural: sky, width: 1024, sun_radiance: 600}}
  - {name: potsdamer_platz_1k, input: "../../../shared/hdri/potsdamer_platz_1k.hdr"}
  - {name: st_fagans_interior_1k, input: "../../../shared/hdri/st_fagans_interior_1k.hdr"}
  - {name: dikhololo_night_1k, input: "../../../shared/hdri/dikhololo_night_1k.hdr"}
