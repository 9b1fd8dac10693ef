# the map file's image is a text file, not a PGM or PNG
name: scn_map_not_an_image
simulation: {dt: 0.01, duration: 30}
world:
  map: maps/not_an_image.yaml
  target: [4.0, 0.0]
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
leader:
  reference: {type: limit_cycle, r_v: 0.8}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
