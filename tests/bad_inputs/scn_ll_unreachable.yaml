# l-l set-points no head placement meets: r3's head 0.5 m from r1 and 0.2 m from r2 needs |p1 p2| >= 0.3 m, but l12 = 0.2 m with d = 0.05 m keeps it within [0.15, 0.25] m
name: scn_ll_unreachable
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
    - {robot: r3, leaders: [r1, r2], law: {type: separation_separation, l_a: 0.5, l_b: 0.2}}
