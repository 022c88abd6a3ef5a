# One job per engine preset (README, "Loading the files in an engine"): the same sunny sky baked for Filament,
# the glTF Sample Viewer, Bevy, Babylon.js, Unity, Unreal and three.js, each in the container, pixel format, frame,
# file names and roughness mapping its engine reads. `envbake verify out/engines-<engine>` checks every file.
output_dir: ../out
defaults:
  input: {procedural: sky, width: 1024, sun_elevation_deg: 25}
  cube_size: 128
jobs:
  - {name: engines-filament, formats: [{engine: filament}]}
  - {name: engines-gltf, formats: [{engine: gltf}]}
  - {name: engines-bevy, formats: [{engine: bevy}]}
  - {name: engines-babylon, formats: [{engine: babylon}]}
  - {name: engines-unity, formats: [{engine: unity}]}
  - {name: engines-unreal, formats: [{engine: unreal}]}
  - {name: engines-three, formats: [{engine: three}]}
