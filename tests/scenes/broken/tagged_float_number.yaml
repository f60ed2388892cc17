# !!float also applies to a quoted "1": no tags on numbers at all.
robot: {preset: dcm_s_cdcr}
obstacles:
  - {type: sphere, center: [30, 0, 180], radius: !!float "1"}
goal: {position: [40, 100, 180]}
