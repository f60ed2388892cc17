# 010 is 8 in YAML 1.1 and 10 in YAML 1.2: refused.
robot: {preset: dcm_s_cdcr}
goal: {position: [40, 100, 180]}
solver: {iterations: 010}
