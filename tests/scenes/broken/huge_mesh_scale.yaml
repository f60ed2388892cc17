robot: {preset: dcm_s_cdcr}
obstacles:
  - {type: mesh, file: ../../../scenes/meshes/cube20.stl, scale: 1e10}
goal: {position: [40, 100, 180]}
