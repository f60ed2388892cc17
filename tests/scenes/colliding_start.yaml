# The start (straight) runs through a sphere: the IK runs still solve the goal, but no motion can
# start from there. plan_scene exits 3 with trajectory.status invalid_start and says what the
# start collides with (docs/errors.md, E8).
robot: {preset: dcm_s_cdcr, radius: 5}
obstacles:
  - {type: sphere, name: on_the_axis, center: [0, 0, 200], radius: 15}
goal: {position: [60, 60, 270], tolerance: 0.01}
solver: {name: pso_lm, seed: 1}
planning: {planner: rrtconnect, time_limit: 5}
