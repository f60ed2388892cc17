robot: {preset: dcm_s_cdcr}
goal: {position: [60, 60, 270]}
planning: {motion_tolerance: 1e-300}
