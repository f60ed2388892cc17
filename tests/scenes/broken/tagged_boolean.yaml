robot: {preset: dcm_s_cdcr}
goal: {position: [40, 100, 180]}
collision: {self_collision: !custom true}
