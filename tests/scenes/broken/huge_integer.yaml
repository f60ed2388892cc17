robot: {preset: dcm_s_cdcr}
goal: {position: [40, 100, 180]}
solver: {max_evaluations: 99999999999999999999999}
