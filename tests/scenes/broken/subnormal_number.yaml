robot: {preset: dcm_s_cdcr}
obstacles:
  - {type: sphere, center: [30, 0, 180], radius: 1e-310}
goal: {position: [40, 100, 180]}
