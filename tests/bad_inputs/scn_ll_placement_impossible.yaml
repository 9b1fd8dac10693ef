# l-l set-points that cannot meet from where the leaders start (1 m apart)
name: scn_ll_placement_impossible
simulation: {dt: 0.01, duration: 30}
world:
  target: [4.0, 0.0]
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: [0, 1.0, 0]}
  - {name: r3, pose: setpoints}
leader:
  reference: {type: limit_cycle}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 240}}
    - {robot: r3, leaders: [r1, r2], law: {type: separation_separation, l_a: 0.2, l_b: 0.2}}
