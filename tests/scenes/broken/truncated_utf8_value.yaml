robot: {preset: dcm_s_cdcr}
goal: {position: [40, 100, 180]}
solver: {name: pso}  # a comment in Latin-1 is not read: café
planning: {planner: "rrtÃ"}
