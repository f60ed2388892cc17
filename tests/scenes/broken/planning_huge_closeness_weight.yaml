robot: {preset: dcm_s_cdcr}
goal: {position: [60, 60, 270]}
planning: {closeness_weight: 1e300}
