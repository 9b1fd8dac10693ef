# a moving obstacle whose speed is not finite
name: scn_motion_speed_inf
simulation: {dt: 0.01, duration: 30}
world:
  target: [4.0, 0.0]
  obstacles:
    - {type: circle, center: [2.0, -0.2], radius: 0.2,
       motion: {type: waypoints, points: [[2.0, -0.2], [2.0, 1.0]], speed: .inf}}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
leader:
  reference: {type: limit_cycle, r_v: 0.8}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
