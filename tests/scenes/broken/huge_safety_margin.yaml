robot: {preset: dcm_s_cdcr}
goal: {position: [40, 100, 180]}
collision: {safety_margin: 1e30}
