# --set simulation.duration=50 --set simulation.dt=1e-6 as a file: 5e7 steps x 3 robots would record about 26 GB, above the 4 GB cap
name: scn_record_too_large
simulation: {dt: 0.000001, duration: 50}
world:
  target: [4.0, 0.0]
  obstacles:
    - {type: circle, center: [2.0, -0.2], radius: 0.2}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
leader:
  reference: {type: limit_cycle, r_v: 0.8}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
