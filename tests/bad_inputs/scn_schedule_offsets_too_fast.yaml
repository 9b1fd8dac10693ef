# new offsets whose transition the drive limits cannot follow, though each component alone could: the square moves 0.3 m back and 0.3 m right, so each offset to r1 moves by (-0.3, -0.3); at l_rate_max 0.25 m/s T = 1.8 s and each component peaks at 0.25 m/s (with the 0.2 m/s reference 0.45 m/s, within v_max 0.5 m/s), but the offset vector at 1.5 x 0.424 m / 1.8 s = 0.354 m/s, which asks 0.554 m/s
name: scn_schedule_offsets_too_fast
simulation: {dt: 0.01, duration: 30}
world:
  target: [4.0, 0.0]
robot_defaults:
  limits: {v_max: 0.5, accel_max: 2.0}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: [-0.3, 0.2, 0]}
  - {name: r3, pose: [-0.3, -0.2, 0]}
leader:
  reference: {type: limit_cycle, speed: 0.2}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1, r3], law: {type: consensus, k: 2, frame: leader, offsets: [[-0.3, 0.2], [0.0, 0.4]]}}
    - {robot: r3, leaders: [r1, r2], law: {type: consensus, k: 2, frame: leader, offsets: [[-0.3, -0.2], [0.0, -0.4]]}}
formation_schedule:
  - {at: 5, l_rate_max: 0.25, l_accel_max: 5, setpoints: {r2: {offsets: [[-0.6, -0.1], [0.0, 0.4]]}, r3: {offsets: [[-0.6, -0.5], [0.0, -0.4]]}}}
