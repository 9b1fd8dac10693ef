# A formation that changes on the move (issue 17): a five-robot wedge meets
# a corridor 0.5 m wide, too narrow for its 0.7 m; it becomes a column to
# pass (on: narrow), opens into the wedge again once all of it is out (on:
# clear), and loses its leader half way to the target: r1 leaves the world
# at 36 s, and r2, the next robot in the team's order, takes over the
# reference from its own pose; the followers of r1 keep the (l, psi) they
# had to r2 at the start (README "Formation schedules", "Leader hand-over").
#
# The wedge is a star (every follower keeps l-psi to r1); the column is a
# chain, each robot keeping (0.25 m, 180 deg) to the one ahead of it (0.3 m
# between centres: l runs from the leader's centre to the follower's head,
# d = 0.05 m ahead of its centre). The narrow change gives r3, r4, r5 a new
# graph (`followers:`) and r2 new set-points to r1; the clear change gives
# the star back. Each new law starts from what it measures to its new leader
# when the change fires, then moves to its set-points along the transition.
# The transitions' rates and accelerations are stated per change; validation
# checks them against the drive limits (with the reference's 0.2 m/s on
# top). The corridor's walls are boxes whose covering discs' r_v circles
# (r_v = 0.25 m) stay clear of the reference's straight line, so the limit
# cycle goes straight through.
name: reconfigure
description: A five-robot wedge that becomes a column to pass a corridor, opens again behind it, and hands its lead over half way
seed: 1
simulation:
  dt: 0.01
  duration: 90
  integrator: rk4
  settling_time: 2.0
world:
  target: [12.0, 0.0]
  arrival_radius: 0.05
  obstacles:
    - {name: wall_left, type: box, center: [3.5, 0.4], size: [2.0, 0.3]}
    - {name: wall_right, type: box, center: [3.5, -0.4], size: [2.0, 0.3]}
robot_defaults:
  radius: 0.05
  head_offset: 0.05
  wheel_separation: 0.1
  limits: {v_max: 0.8, omega_max: 6.0, accel_max: 2.0, wheel_speed_max: 0.9}
robots:
  - {name: r1, pose_deg: [0.0, 0.0, 0.0]}
  - {name: r2, pose: setpoints}
  - {name: r3, pose: setpoints}
  - {name: r4, pose: setpoints}
  - {name: r5, pose: setpoints}
leader:
  reference: {type: limit_cycle, r_v: 0.25, speed: 0.2}
  tracking: {type: kanayama, k1: 2.0, k2: 25.0, k3: 10.0}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 150, k_l: 2, k_psi: 2}}
    - {robot: r3, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 210, k_l: 2, k_psi: 2}}
    - {robot: r4, leaders: [r1], law: {type: separation_bearing, l: 0.6, psi_deg: 150, k_l: 2, k_psi: 2}}
    - {robot: r5, leaders: [r1], law: {type: separation_bearing, l: 0.6, psi_deg: 210, k_l: 2, k_psi: 2}}
formation_schedule:
  # The wedge becomes a column before the corridor: 2 m of look-ahead leave the
  # 7.5 s transition (r3 and r5 turn about 100 deg round the robot ahead at
  # 20 deg/s) 0.5 m of travel to spare before the leader enters.
  - on: narrow
    look_ahead: 2.0
    margin: 0.05
    l_rate_max: 0.15
    l_accel_max: 0.1
    psi_rate_max_deg: 20
    psi_accel_max_deg: 20
    setpoints:
      r2: {l: 0.25, psi_deg: 180}
    followers:
      - {robot: r3, leaders: [r2], law: {type: separation_bearing, l: 0.25, psi_deg: 180, k_l: 2, k_psi: 2}}
      - {robot: r4, leaders: [r3], law: {type: separation_bearing, l: 0.25, psi_deg: 180, k_l: 2, k_psi: 2}}
      - {robot: r5, leaders: [r4], law: {type: separation_bearing, l: 0.25, psi_deg: 180, k_l: 2, k_psi: 2}}
  # ... and opens into the wedge (the star) again once the whole column is out.
  - on: clear
    look_ahead: 0.5
    margin: 0.05
    l_rate_max: 0.15
    l_accel_max: 0.1
    psi_rate_max_deg: 20
    psi_accel_max_deg: 20
    setpoints:
      r2: {l: 0.3, psi_deg: 150}
    followers:
      - {robot: r3, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 210, k_l: 2, k_psi: 2}}
      - {robot: r4, leaders: [r1], law: {type: separation_bearing, l: 0.6, psi_deg: 150, k_l: 2, k_psi: 2}}
      - {robot: r5, leaders: [r1], law: {type: separation_bearing, l: 0.6, psi_deg: 210, k_l: 2, k_psi: 2}}
faults:
  dropouts:
    dropouts:
      - {robot: r1, time: 36.0, mode: leave}
