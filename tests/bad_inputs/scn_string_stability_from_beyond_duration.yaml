# string stability's peaks from after the run's end: no peak would ever be measured
name: scn_string_stability_from_beyond_duration
simulation: {dt: 0.01, duration: 30, string_stability_from: 31}
world:
  target: [4.0, 0.0]
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
  - {name: r3, pose: setpoints}
leader:
  reference: {type: line}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r3, leaders: [r2], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
