# Every part of the scene format: a preset robot with one section overridden, one obstacle of
# each shape type, a start configuration, a goal, solver and collision options.
# Units: millimetres and radians. Reference: docs/scene_format.md.
robot:
  preset: dcm_s_cdcr
  radius: 8                   # backbone radius of every section (mm)
  sections:                   # one entry per preset section; {} keeps it as it is
    - {}
    - {}
    - {theta_min: -1.5, theta_max: 1.5}
    - {radius: 6}             # a thinner last section

obstacles:
  - {type: sphere, name: ball, center: [30, 0, 180], radius: 20}
  - {type: box, center: [0, 80, 100], size: [40, 20, 60], rpy: [0, 0, 0.3]}
  - type: cylinder
    name: pillar
    center: [-80, 0, 150]
    radius: 10
    length: 120               # along the cylinder's local z axis
    rpy: [0, 0, 0]
  - {type: capsule, center: [60, -60, 250], radius: 10, length: 120, rpy: [1.5708, 0, 0]}
  - {type: mesh, file: meshes/cube20.stl, position: [-60, -60, 300], rpy: [0, 0, 0.7854], scale: 1.5}

start: {q: [0, 0.1, 0, -0.1]}
goal: {position: [40, 100, 180], tolerance: 0.05}
solver: {name: pso, population: 30, iterations: 100, seed: 7, max_evaluations: 5000, time_limit_ms: 250,
         stop_at_tolerance: true}
collision: {safety_margin: 2, penalty_weight: 1000, capsules_per_section: 8, self_collision: true}
