# r2 follows r3 and r3 follows r2
name: scn_graph_two_cycle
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
    - {robot: r2, leaders: [r3], law: {type: separation_bearing, l: 0.2, psi_deg: 240}}
    - {robot: r3, leaders: [r2], law: {type: separation_bearing, l: 0.2, psi_deg: 120}}
