output_dir: out
device: auto
defaults:
  input: {procedural: sky, width: 64}
  cube_size: 8
include: [inc.yaml]
jobs:
  - name: a
    rotation_deg: 90
    specular: {levels: auto, error_target: 0.02, method: fis, samples: 64}
    irradiance: {cube_size: 8, sh_window: auto, form: auto}
    dfg: {size: 32, multiscatter: true}
    cdf: {width: 64, alias: true, mis_compensation: true}
    formats: [{format: auto, among: [rgbm, rgbd, half]}, {engine: filament}, {format: ktx2, pixel: auto}]
#--8<--
output_dir: elsewhere
jobs:
  - {name: b, input: {procedural: point, width: 32}, formats: [{format: dds, pixel: rgb9e5}, {format: env}]}
  - {name: "c.{face}", input: maps/{face}.hdr, cube_size: auto}
