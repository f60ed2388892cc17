# yes/no/on/off are YAML 1.1 booleans (and Norway's country code): refused.
robot: {preset: dcm_s_cdcr}
goal: {position: [40, 100, 180]}
collision: {self_collision: yes}
