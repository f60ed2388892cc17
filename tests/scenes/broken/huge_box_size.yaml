robot: {preset: dcm_s_cdcr}
obstacles:
  - {type: box, center: [0, 0, 100], size: [10, 1e12, 10]}
goal: {position: [40, 100, 180]}
