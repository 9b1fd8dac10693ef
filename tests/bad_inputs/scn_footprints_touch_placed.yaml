# an l-l follower whose set-points put its footprint exactly against its first
# leader's: placed on them, r3's head is at (0.15, 0), 0.15 m from r1 and 0.25 m
# from r2, so its centre (d = 0.05 m behind, heading 0) is 0.1 m from r1's,
# the sum of their radii, up to rounding: 1.4e-17 m clear
name: scn_footprints_touch_placed
simulation: {dt: 0.01, duration: 30}
world:
  target: [4.0, 0.0]
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: [0.15, 0.25, 0]}
  - {name: r3, pose: setpoints, mirror: true}
leader:
  reference: {type: limit_cycle}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.25, psi_deg: 90}}
    - {robot: r3, leaders: [r1, r2], law: {type: separation_separation, l_a: 0.15, l_b: 0.25}}
