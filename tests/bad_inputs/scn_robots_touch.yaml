# two robots whose footprints touch: r2's centre one rounding step (1.4e-17 m)
# beyond the sum of the radii (0.1 m) from r1's
name: scn_robots_touch
simulation: {dt: 0.01, duration: 30}
world:
  target: [4.0, 0.0]
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: [0.10000000000000002, 0, 0]}
leader:
  reference: {type: limit_cycle}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
