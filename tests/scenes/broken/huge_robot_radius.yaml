robot: {preset: dcm_s_cdcr, radius: 2e9}
goal: {position: [40, 100, 180]}
