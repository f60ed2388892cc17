robot: {preset: dcm_s_cdcr}
goal: {position: [40, 100, 180]}
solver: {population: 1e3}
