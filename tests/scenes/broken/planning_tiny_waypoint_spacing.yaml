# distance / 1e-300 would overflow the step count.
robot: {preset: dcm_s_cdcr}
goal: {position: [60, 60, 270]}
planning: {waypoint_spacing: 1e-300}
