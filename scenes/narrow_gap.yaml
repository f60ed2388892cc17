# A narrow gap: the paper's robot (10 mm thick) must thread a 16 mm slot between two plates,
# 3 mm of play on each side, then bend around a lid right above the slot to reach a goal over
# the right-hand plate. Nothing else reaches the goal: the plates are too wide to go around.
# Most unpenalised IK solutions run through a plate (plan_scene --no-penalty --runs 50); the
# penalised search needs more iterations than the paper's 80 to stay inside the slot in every
# run (docs/plan_scene.md lists the measured success rates and times).
robot:
  preset: dcm_s_cdcr
  radius: 5
obstacles:
  # Plates 20 mm thick at z = 100..120; the slot between them is |x| < 8, open along y.
  - {type: box, name: plate_left,  center: [-108, 0, 110], size: [200, 300, 20]}
  - {type: box, name: plate_right, center: [108, 0, 110], size: [200, 300, 20]}
  # A lid 85 mm above the slot: the robot cannot leave the slot straight up.
  - {type: box, name: lid, center: [0, 0, 215], size: [80, 80, 20]}
start: {q: [0, 1.5, 0, 0]}        # up through the slot, bent along it (y): clear of everything
goal: {position: [120, 40, 220], tolerance: 0.01}
solver: {name: pso_lm, population: 20, iterations: 200, seed: 1, stop_at_tolerance: true}
collision: {safety_margin: 2, penalty_weight: 1000, capsules_per_section: 8, self_collision: true}
planning: {planner: rrtconnect, time_limit: 10, seed: 1}    # plan the motion from the start (docs/planning.md)
