# r3 leaves its place beside r2 for one 0.3 m behind it: from where it stands in the wedge (0.3 m off r2, at 270 deg) the bearing swings 90 deg at 200 deg/s, which with the reference's 0.2 m/s is faster than its 0.5 m/s
name: scn_schedule_graph_too_fast
simulation: {dt: 0.01, duration: 30}
world:
  target: [4.0, 0.0]
robot_defaults:
  limits: {v_max: 0.5, accel_max: 2.0}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
  - {name: r3, pose: setpoints}
leader:
  reference: {type: limit_cycle, speed: 0.2}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 150}}
    - {robot: r3, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 210}}
formation_schedule:
  - {at: 5, psi_rate_max_deg: 200, psi_accel_max_deg: 2000, followers: [{robot: r3, leaders: [r2], law: {type: separation_bearing, l: 0.3, psi_deg: 180}}]}
