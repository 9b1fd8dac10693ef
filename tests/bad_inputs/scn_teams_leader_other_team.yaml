# a follower that names a robot of another team
name: scn_teams_leader_other_team
simulation: {dt: 0.01, duration: 30}
world:
  obstacles: []
leader:
  reference: {type: limit_cycle, r_v: 0.8}
  tracking: {type: kanayama}
teams:
  - name: east
    target: [4.0, 0.0]
    robots:
      - {name: a, pose: [0, 0, 0]}
      - {name: b, pose: setpoints}
    formation:
      followers:
        - {robot: b, leaders: [a], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
  - name: west
    target: [0.0, 1.0]
    robots:
      - {name: c, pose: [4, 1, 3.14159]}
      - {name: d, pose: setpoints}
    formation:
      followers:
        - {robot: d, leaders: [a], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
