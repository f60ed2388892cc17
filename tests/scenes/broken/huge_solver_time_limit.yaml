robot: {preset: dcm_s_cdcr}
goal: {position: [40, 100, 180]}
solver: {time_limit_ms: 1e308}
