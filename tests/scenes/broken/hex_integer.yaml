robot: {preset: dcm_s_cdcr}
goal: {position: [40, 100, 180]}
solver: {iterations: 0x10}
