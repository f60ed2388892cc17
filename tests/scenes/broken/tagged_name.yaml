robot: {preset: dcm_s_cdcr}
obstacles:
  - {type: sphere, name: !!int 5, center: [30, 0, 180], radius: 1}
goal: {position: [40, 100, 180]}
