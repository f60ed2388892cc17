# A scene that solves in microseconds (two agents, one iteration): for tests of the program's
# outputs with many runs (tests/apps/check_outputs.sh), not of the solver.
robot:
  preset: dcm_s_cdcr
goal:
  position: [60, 60, 270]
solver:
  name: pso
  population: 2
  iterations: 1
obstacles:
  - {type: sphere, name: ball, center: [100, 0, 200], radius: 20}
