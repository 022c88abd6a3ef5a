# Five bakes with every default product: the demo sky, three full-size equirects with a sun, lamps and a sunset, and
# the full-size OpenEXR cube. The maps are in ../shared/hdri (tests/data/README.md lists them).
output_dir: ../../out/bench
jobs:
  - name: demo
    input: {procedural: sky, width: 1024, sun_elevation_deg: 35, sun_azimuth_deg: 60, sun_diameter_deg: 0.53,
            sun_radiance: [52000, 50000, 47000]}
    cube_size: 256
  - {name: venice, input: ../../../shared/hdri/venice_sunset_1k.hdr, cube_size: 256}
  - {name: pedestrian, input: ../../../shared/hdri/pedestrian_overpass_1k.hdr, cube_size: 256}
  - {name: interior, input: ../../../shared/hdri/st_fagans_interior_1k.hdr, cube_size: 256}
  - {name: stage, input: ../../../shared/hdri/StageEnvCube.exr}
