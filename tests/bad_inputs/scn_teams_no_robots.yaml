# a team with no robots
name: scn_teams_no_robots
simulation: {dt: 0.01, duration: 30}
world:
  obstacles: []
leader:
  reference: {type: limit_cycle, r_v: 0.8}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: b, leaders: [a], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
teams:
  - name: east
    target: [4.0, 0.0]
    robots:
      - {name: a, pose: [0, 0, 0]}
      - {name: b, pose: setpoints}
  - name: west
    target: [0.0, 0.0]
    robots: []
