robot: {preset: dcm_s_cdcr}
goal: {position: [40, 100, 180]}
collision: {penalty_weight: 1e13}
