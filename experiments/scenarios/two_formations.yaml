# Two formations of three robots that swap sides (issue 15): `east` starts
# at x = 0 and goes to x = 5, `west` starts at x = 5 and goes to x = 0,
# head on, 0.1 m apart sideways. Every robot has the CBF safety filter
# (README "Safety filters"): it sees the other team's robots (not its own:
# the formation laws keep those apart) and changes its command as little as
# it can to keep 0.05 m between footprints. Both reach their targets with no
# collision. With every leader on a straight line and no filter,
#   lcform run experiments/scenarios/two_formations.yaml \
#     --set 'leader.reference={type: line, speed: 0.2}' --set 'robot_defaults.safety_filter=null'
# the formations drive into each other.
name: two_formations
description: Two 3-robot formations swapping sides through each other, with the CBF safety filter
seed: 1
simulation:
  dt: 0.01
  duration: 80
  integrator: rk4
  record_every: 1
  settling_time: 2.0
world:
  arrival_radius: 0.05
  obstacles: []
robot_defaults:
  radius: 0.05
  head_offset: 0.05
  wheel_separation: 0.1
  limits: {v_max: 0.5, omega_max: 4.0, wheel_speed_max: 0.6}
  safety_filter: {type: cbf, safety_distance: 0.05, gain: 3.0, sensing_range: 1.0}
leader:
  reference: {type: limit_cycle, speed: 0.2}
  tracking: {type: kanayama, k1: 2.0, k2: 25.0, k3: 10.0}
formation:
  preset: SB12C_SB13SB23C
  l12: 0.2
  psi12_deg: 260
  l13: 0.2
  l23: 0.2
  k_l: 2.0
  k_psi: 2.0
teams:
  - name: east
    target: [5.0, 0.05]
    robots:
      - {name: e1, pose_deg: [0.0, 0.05, 0.0]}
      - {name: e2, pose: setpoints}
      - {name: e3, pose: setpoints, mirror: true}
  - name: west
    target: [0.0, -0.05]
    robots:
      - {name: w1, pose_deg: [5.0, -0.05, 180.0]}
      - {name: w2, pose: setpoints}
      - {name: w3, pose: setpoints, mirror: true}
