# A capsule of length 1e155 through the robot: its squared length overflows, so it would vanish.
robot: {preset: dcm_s_cdcr}
obstacles:
  - {type: capsule, center: [0, 0, 100], radius: 5, length: 1e155}
goal: {position: [40, 100, 180]}
