# a new law whose gain the time step cannot sample (k_l dt = 1.5)
name: scn_schedule_graph_gain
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
  - {at: 5, followers: [{robot: r3, leaders: [r2], law: {type: separation_bearing, l: 0.3, psi_deg: 180, k_l: 150}}]}
