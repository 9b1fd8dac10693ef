# the target inside the r_v circle of a box's covering disc
name: scn_target_in_rv_box
simulation: {dt: 0.01, duration: 30}
world:
  target: [2.6, 0.1]
  obstacles:
    - {type: box, center: [2.0, -0.2], size: [0.4, 1.2], angle_deg: 0}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
leader:
  reference: {type: limit_cycle, r_v: 0.8}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
