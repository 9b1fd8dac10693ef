# A consensus square that becomes a line to pass a gap (README "Formation
# schedules", docs/equations.md sections 16 and 17): consensus.yaml's four
# followers, on its graph with cycles (r2-r3, r2-r4-r5-r3-r2), with offsets in
# the leader's frame, meet reconfigure.yaml's corridor (0.5 m wide, 2 m long).
# A formation schedule moves every follower's offsets (a consensus law's
# set-points, two per neighbour) along one trapezoid:
#
# - square: head points relative to the leader's r2 (-0.3, 0.2),
#   r3 (-0.3, -0.2), r4 (-0.6, 0.2), r5 (-0.6, -0.2) m (0.5 m wide with the
#   footprints: too wide for the corridor);
# - line (a column on the leader's track): r2 (-0.25, 0), r3 (-0.5, 0),
#   r4 (-0.75, 0), r5 (-1.0, 0) m;
# - each follower's offsets are the differences along its edges,
#   p_i - p_j (consistent: the formation exists, section 16).
#
# `on: narrow` fires when the free width 2 m ahead falls below the square's
# width + 5 cm; the largest component change (r5's dx to r3 and r4, 0.4 m)
# at l_rate_max 0.1 m/s sets the transition to 6 s. `on: clear` opens the
# square again once the whole line is out.
name: consensus_reshape
description: A consensus square that becomes a line to pass a corridor and opens again behind it
seed: 1
simulation:
  dt: 0.01
  duration: 80
  integrator: rk4
  settling_time: 2.0
world:
  target: [8.0, 0.0]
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
  - {name: r1, pose: [0.0, 0.0, 0.0]}
  # On the square (a consensus graph with cycles cannot be placed by `pose: setpoints`).
  - {name: r2, pose: [-0.3, 0.2, 0.0]}
  - {name: r3, pose: [-0.3, -0.2, 0.0]}
  - {name: r4, pose: [-0.6, 0.2, 0.0]}
  - {name: r5, pose: [-0.6, -0.2, 0.0]}
leader:
  reference: {type: limit_cycle, r_v: 0.25, speed: 0.2}
  tracking: {type: kanayama, k1: 2.0, k2: 25.0, k3: 10.0}
formation:
  followers:
    - {robot: r2, leaders: [r1, r3, r4],
       law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.3, 0.2], [0.0, 0.4], [0.3, 0.0]]}}
    - {robot: r3, leaders: [r1, r2, r5],
       law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.3, -0.2], [0.0, -0.4], [0.3, 0.0]]}}
    - {robot: r4, leaders: [r2, r5],
       law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.3, 0.0], [0.0, 0.4]]}}
    - {robot: r5, leaders: [r3, r4],
       law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.3, 0.0], [0.0, -0.4]]}}
formation_schedule:
  # The square becomes the line before the corridor.
  - on: narrow
    look_ahead: 2.0
    margin: 0.05
    l_rate_max: 0.1
    l_accel_max: 0.1
    setpoints:
      r2: {offsets: [[-0.25, 0.0], [0.25, 0.0], [0.5, 0.0]]}
      r3: {offsets: [[-0.5, 0.0], [-0.25, 0.0], [0.5, 0.0]]}
      r4: {offsets: [[-0.5, 0.0], [0.25, 0.0]]}
      r5: {offsets: [[-0.5, 0.0], [-0.25, 0.0]]}
  # ... and opens into the square again once all of it is out.
  - on: clear
    look_ahead: 0.5
    margin: 0.05
    l_rate_max: 0.1
    l_accel_max: 0.1
    setpoints:
      r2: {offsets: [[-0.3, 0.2], [0.0, 0.4], [0.3, 0.0]]}
      r3: {offsets: [[-0.3, -0.2], [0.0, -0.4], [0.3, 0.0]]}
      r4: {offsets: [[-0.3, 0.0], [0.0, 0.4]]}
      r5: {offsets: [[-0.3, 0.0], [0.0, -0.4]]}
