# Experiment 2 of Djedili et al. (section 4.2) as a motion: the tip follows the line
# [10t, 0, 360 - 10t] mm, t = 0..10, point to point, now among obstacles. The paper's line is in
# free space; the obstacles here stand beside it so that the IK choice matters: the robot must
# keep its body clear while the tip descends along the line.
robot:
  preset: dcm_s_cdcr
  radius: 5
obstacles:
  - {type: sphere, name: front_sphere, center: [60, 70, 180], radius: 35}
  - {type: sphere, name: back_sphere, center: [-50, -60, 220], radius: 30}
  - {type: cylinder, name: post, center: [80, -60, 120], radius: 12, length: 240}
start: {q: [0, 0, 0, 0]}            # straight: the line's t = 0 point [0, 0, 360]
goal: {position: [100, 0, 260], tolerance: 0.01}   # t = 10
solver: {name: pso_lm, population: 20, iterations: 80, seed: 1, stop_at_tolerance: true}
collision: {safety_margin: 2, penalty_weight: 1000, capsules_per_section: 8, self_collision: true}
planning:
  planner: rrtconnect
  time_limit: 5
  seed: 1
  # t = 1..9; the goal is t = 10 and the start t = 0.
  waypoints: [[10, 0, 350], [20, 0, 340], [30, 0, 330], [40, 0, 320], [50, 0, 310],
              [60, 0, 300], [70, 0, 290], [80, 0, 280], [90, 0, 270]]
  closest_to_previous: true
  closeness_weight: 0.001
  candidates: 4
