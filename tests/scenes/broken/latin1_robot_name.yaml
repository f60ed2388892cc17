robot: {preset: dcm_s_cdcr, name: "röbot"}
goal: {position: [40, 100, 180]}
