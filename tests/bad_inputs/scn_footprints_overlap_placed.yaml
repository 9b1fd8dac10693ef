# two followers on the same set-points to r1: placed on top of each other
name: scn_footprints_overlap_placed
simulation: {dt: 0.01, duration: 30}
world:
  target: [4.0, 0.0]
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
  - {name: r3, pose: setpoints}
leader:
  reference: {type: limit_cycle}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 240}}
    - {robot: r3, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 240}}
