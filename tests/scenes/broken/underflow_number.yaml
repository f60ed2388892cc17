# 1e-400 is not 0: say so rather than 'must be > 0 (got 0)'.
robot: {preset: dcm_s_cdcr}
obstacles:
  - {type: sphere, center: [30, 0, 180], radius: 1e-400}
goal: {position: [40, 100, 180]}
