# a consensus follower's new offsets with a point that is not a pair of numbers
name: scn_schedule_offsets_text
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
  - {at: 5, setpoints: {r2: {offsets: [[-0.3, wide], [0.0, 0.3]]}}}
