# a polygon whose edges cross (a bow tie): not simple
name: scn_polygon_self_intersecting
simulation: {dt: 0.01, duration: 30}
world:
  target: [4.0, 0.0]
  obstacles:
    - {type: polygon, points: [[2.0, -0.5], [3.0, 0.5], [3.0, -0.5], [2.0, 0.5]]}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
leader:
  reference: {type: limit_cycle, r_v: 0.8}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
