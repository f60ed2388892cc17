# A section of 1e-9 mm (1 pm): a unit mistake; curvature theta / length overflows for tinier ones.
robot:
  sections:
    - {length: 90}
    - {length: 1e-9}
goal: {position: [40, 100, 180]}
