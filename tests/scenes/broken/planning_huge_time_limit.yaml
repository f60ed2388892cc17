# 1e308 s timed out after 0.4 ms (the chrono conversion wrapped): refused above 1e6 s.
robot: {preset: dcm_s_cdcr}
goal: {position: [60, 60, 270]}
planning: {time_limit: 1e308}
