robot: {preset: dcm_s_cdcr}
goal:
  position: [40, 1e300, 180]
