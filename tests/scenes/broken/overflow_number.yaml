# 1e400 is beyond the double range: reported as written, not as inf.
robot: {preset: dcm_s_cdcr}
goal: {position: [40, 1e400, 180]}
