# levels: auto (docs/accuracy.md "Sized to the scene"): build/envbake bake bench/results/levels_auto.yaml
output_dir: ../../out/levels_auto
defaults:
  specular: {levels: auto}
  gltf_light: false
jobs:
  - {name: KernerEnvLatLong, input: "../../../shared/hdri/KernerEnvLatLong.exr"}
  - {name: StageEnvCube, input: "../../../shared/hdri/StageEnvCube.exr"}
  - {name: blender_world_forest, input: "../../../shared/hdri/blender_world_forest.exr"}
  - {name: dikhololo_night_1k, input: "../../../shared/hdri/dikhololo_night_1k.hdr"}
  - {name: pedestrian_overpass_1k, input: "../../../shared/hdri/pedestrian_overpass_1k.hdr"}
  - {name: potsdamer_platz_1k, input: "../../../shared/hdri/potsdamer_platz_1k.hdr"}
  - {name: st_fagans_interior_1k, input: "../../../shared/hdri/st_fagans_interior_1k.hdr"}
  - {name: venice_sunset_1k, input: "../../../shared/hdri/venice_sunset_1k.hdr"}
  - {name: sun_1e2, input: {procedural: sky, width: 1024, sun_radiance: 60}}
  - {name: sun_1e2_at_4pc, input: {procedural: sky, width: 1024, sun_radiance: 60}, specular: {levels: auto, error_target: 0.04}}
  - {name: sun_1e3, input: {procedural: sky, width: 1024, sun_radiance: 600}}
  - {name: sun_1e4, input: {procedural: sky, width: 1024, sun_radiance: 6000}}
  - {name: sun_1e5, input: {procedural: sky, width: 1024, sun_radiance: 60000}}
  - {name: sun_1e6, input: {procedural: sky, width: 1024, sun_radiance: 600000}}
  - {name: overcast_1k, input: {procedural: sky, width: 1024, sun_radiance: [0, 0, 0], zenith: [0.6, 0.62, 0.66], horizon: [1, 1, 1], ground: [1, 1, 1]}}
  - {name: overcast_1k_at_4pc, input: {procedural: sky, width: 1024, sun_radiance: [0, 0, 0], zenith: [0.6, 0.62, 0.66], horizon: [1, 1, 1], ground: [1, 1, 1]}, specular: {levels: auto, error_target: 0.04}}
  - {name: overcast_sun_1k, input: {procedural: sky, width: 1024, sun_radiance: [50000, 50000, 50000], zenith: [0.6, 0.62, 0.66], horizon: [1, 1, 1], ground: [1, 1, 1]}}
  - {name: overcast_4k, input: {procedural: sky, width: 4096, sun_radiance: [0, 0, 0], zenith: [0.6, 0.62, 0.66], horizon: [1, 1, 1], ground: [1, 1, 1]}}
  - {name: overcast_4k_at_4pc, input: {procedural: sky, width: 4096, sun_radiance: [0, 0, 0], zenith: [0.6, 0.62, 0.66], horizon: [1, 1, 1], ground: [1, 1, 1]}, specular: {levels: auto, error_target: 0.04}}
