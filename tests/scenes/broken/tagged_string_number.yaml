# !!str makes 20 a string: refused as a quoted "20" is.
robot: {preset: dcm_s_cdcr}
obstacles:
  - {type: sphere, center: [30, 0, 180], radius: !!str 20}
goal: {position: [40, 100, 180]}
