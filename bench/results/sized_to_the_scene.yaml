output_dir: ../../out/sized_to_the_scene
jobs:
  - {name: KernerEnvLatLong, input: "../../../shared/hdri/KernerEnvLatLong.exr", irradiance: {form: auto}}
  - {name: StageEnvCube, input: "../../../shared/hdri/StageEnvCube.exr", irradiance: {form: auto}}
  - {name: blender_world_forest, input: "../../../shared/hdri/blender_world_forest.exr", irradiance: {form: auto}}
  - {name: dikhololo_night_1k, input: "../../../shared/hdri/dikhololo_night_1k.hdr", irradiance: {form: auto}}
  - {name: pedestrian_overpass_1k, input: "../../../shared/hdri/pedestrian_overpass_1k.hdr", irradiance: {form: auto}}
  - {name: potsdamer_platz_1k, input: "../../../shared/hdri/potsdamer_platz_1k.hdr", irradiance: {form: auto}}
  - {name: st_fagans_interior_1k, input: "../../../shared/hdri/st_fagans_interior_1k.hdr", irradiance: {form: auto}}
  - {name: venice_sunset_1k, input: "../../../shared/hdri/venice_sunset_1k.hdr", irradiance: {form: auto}}
  - {name: sun_1e2, input: {procedural: sky, width: 1024, sun_radiance: 60}, irradiance: {form: auto}}
  - {name: sun_1e3, input: {procedural: sky, width: 1024, sun_radiance: 600}, irradiance: {form: auto}}
  - {name: sun_1e4, input: {procedural: sky, width: 1024, sun_radiance: 6000}, irradiance: {form: auto}}
  - {name: sun_1e5, input: {procedural: sky, width: 1024, sun_radiance: 60000}, irradiance: {form: auto}}
  - {name: sun_1e6, input: {procedural: sky, width: 1024, sun_radiance: 600000}, irradiance: {form: auto}}
  - {name: overcast_1k, input: {procedural: sky, width: 1024, sun_radiance: [0, 0, 0], zenith: [0.6, 0.62, 0.66], horizon: [1, 1, 1], ground: [1, 1, 1]}, irradiance: {form: auto}}
  - {name: overcast_sun_1k, input: {procedural: sky, width: 1024, sun_radiance: [50000, 50000, 50000], zenith: [0.6, 0.62, 0.66], horizon: [1, 1, 1], ground: [1, 1, 1]}, irradiance: {form: auto}}
  - {name: overcast_4k, input: {procedural: sky, width: 4096, sun_radiance: [0, 0, 0], zenith: [0.6, 0.62, 0.66], horizon: [1, 1, 1], ground: [1, 1, 1]}, irradiance: {form: auto}}
