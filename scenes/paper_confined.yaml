# Experiment 3 of Djedili et al. (section 4.3, Fig. 5): IK in a confined environment.
# The paper's DCM-S-CDCR starts straight (tip at [0, 0, 360] mm) and must reach [40, 100, 180]
# mm beside two obstacles at [30, 0, 180] and [30, 0, 280]. The paper gives neither the
# obstacles' sizes nor the robot's radius; arcik chooses them so that the experiment means
# something (docs/experiments.md, "Experiment 3"):
#
# - With this (tangent-continuous) model every IK solution for this goal keeps its backbone
#   between 74.5 and 100.5 mm from the first centre (the upper end is the goal itself, 100.5 mm
#   from it) and at least 94.7 mm from the second (measured over 1000 unobstructed pso_lm
#   solutions). Obstacles smaller than sphere radius + robot radius = 74.5 mm can therefore
#   never be touched, and at 100.5 mm the goal itself would be inside.
# - Sphere radius 80 mm and robot radius 10 mm (a 20 mm thick robot) put the collision limit at
#   90 mm: the solution branches that swing over the first sphere collide (about 20 of 50 random
#   PSO solutions, Fig. 5a), and the branches that reach the goal from the free side keep up to
#   10.5 mm of clearance, more than the 2 mm safety margin, so a penalised search can stay clear
#   (Fig. 5b).
# - The price: the straight pose, 30 mm from both centres, lies inside both spheres, at any
#   sizes that make the experiment meaningful (sphere + robot radius >= 74.5 mm > 30 mm). The IK
#   experiment does not move the robot (as in the paper, each solve is a random search from a
#   random population), but a motion must start collision-free: the scene starts leaning away
#   from the spheres (module 1 bent by -1 rad towards -x, clearance 24 mm), and the planning
#   section below moves the robot from there around the spheres to the goal.
#
# Solver: pso_lm (arcik's default) reaches the 0.01 mm tolerance in every run. The paper used
# PSO with 20 particles x 80 iterations; apps/confined_experiment runs both (docs/experiments.md).
robot:
  preset: dcm_s_cdcr      # 4 x 90 mm, bending planes 0, pi/2, 0, pi/2, |theta| <= 2 pi / 3
  radius: 10              # mm, backbone (tube) radius of every section
obstacles:
  - {type: sphere, name: lower_sphere, center: [30, 0, 180], radius: 80}
  - {type: sphere, name: upper_sphere, center: [30, 0, 280], radius: 80}
start: {q: [-1.0, 0, 0, 0]}         # leaning away from the spheres (the straight pose collides, see above)
goal: {position: [40, 100, 180], tolerance: 0.01}
solver: {name: pso_lm, population: 20, iterations: 80, seed: 1, stop_at_tolerance: true}
collision: {safety_margin: 2, penalty_weight: 1000, capsules_per_section: 8, self_collision: true}
planning: {planner: rrtconnect, time_limit: 10, seed: 1, motion_tolerance: 0.5}
