# a box with a side of length 0
name: scn_zero_box_side
simulation: {dt: 0.01, duration: 30}
world:
  target: [4.0, 0.0]
  obstacles:
    - {type: box, center: [2.0, -0.2], size: [0.0, 0.3]}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
leader:
  reference: {type: limit_cycle, r_v: 0.8}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
