# A section of 1e300 mm: accepted once, then the solve failed with 'values: must be finite'.
robot:
  sections:
    - {length: 1e300}
goal: {position: [40, 100, 180]}
