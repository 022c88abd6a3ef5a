# The eight full-size maps of ../shared/hdri as bench/vs-cmgen bakes them: cube 256, the specular chain down to 8,
# the 32^2 irradiance cube and SH9, no DFG (pass --preview off through BAKE_ARGS for the issue-16 measurements).
# tests/data/README.md lists the maps.
output_dir: ../../out/bench
jobs:
  - {name: kerner, input: ../../../shared/hdri/KernerEnvLatLong.exr, cube_size: 256, specular: {min_face_size: 8}, irradiance: {cube_size: 32}, dfg: false}
  - {name: stage, input: ../../../shared/hdri/StageEnvCube.exr, cube_size: 256, specular: {min_face_size: 8}, irradiance: {cube_size: 32}, dfg: false}
  - {name: forest, input: ../../../shared/hdri/blender_world_forest.exr, cube_size: 256, specular: {min_face_size: 8}, irradiance: {cube_size: 32}, dfg: false}
  - {name: dikhololo, input: ../../../shared/hdri/dikhololo_night_1k.hdr, cube_size: 256, specular: {min_face_size: 8}, irradiance: {cube_size: 32}, dfg: false}
  - {name: pedestrian, input: ../../../shared/hdri/pedestrian_overpass_1k.hdr, cube_size: 256, specular: {min_face_size: 8}, irradiance: {cube_size: 32}, dfg: false}
  - {name: potsdamer, input: ../../../shared/hdri/potsdamer_platz_1k.hdr, cube_size: 256, specular: {min_face_size: 8}, irradiance: {cube_size: 32}, dfg: false}
  - {name: st_fagans, input: ../../../shared/hdri/st_fagans_interior_1k.hdr, cube_size: 256, specular: {min_face_size: 8}, irradiance: {cube_size: 32}, dfg: false}
  - {name: venice, input: ../../../shared/hdri/venice_sunset_1k.hdr, cube_size: 256, specular: {min_face_size: 8}, irradiance: {cube_size: 32}, dfg: false}
