# 2^64 would wrap to 0.
robot: {preset: dcm_s_cdcr}
goal: {position: [40, 100, 180]}
solver: {seed: 18446744073709551616}
