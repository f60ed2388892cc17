# A Latin-1 obstacle name (0xE9 for e-acute): the JSON output could not be written.
robot: {preset: dcm_s_cdcr}
obstacles:
  - {type: sphere, name: café, center: [30, 0, 180], radius: 20}
goal: {position: [40, 100, 180]}
