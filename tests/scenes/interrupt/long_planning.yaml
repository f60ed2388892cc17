# The paper's confined scene planned with RRT* for up to five minutes (it improves its path
# until the time limit): plan_scene is interrupted in the middle of it by
# tests/apps/check_interrupt.sh (SIGINT, SIGTERM, --time-limit).
robot: {preset: dcm_s_cdcr, radius: 10}
obstacles:
  - {type: sphere, name: lower_sphere, center: [30, 0, 180], radius: 80}
  - {type: sphere, name: upper_sphere, center: [30, 0, 280], radius: 80}
start: {theta: [-1.0, 0, 0, 0]}
goal: {position: [40, 100, 180], tolerance: 0.01}
solver: {name: pso_lm, seed: 1}
collision: {safety_margin: 2, penalty_weight: 1000}
planning: {planner: rrtstar, time_limit: 300, stop_at_first_solution: false, seed: 1}
