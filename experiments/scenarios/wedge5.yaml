# A five-robot wedge through the paper's world: the leader r1 in front, r2 and
# r3 on its wings (l-psi to r1), r4 behind r2 (l-psi to r2), r5 behind r3
# holding distances to r1 and r3 (l-l); formation radius about 0.8 m. The
# followers start on their set-points; robots have the drive limits of small
# differential-drive robots. The tuning problem experiments/tuning/wedge5_gains.yaml
# tunes its eleven gains under the README's sensing faults.
name: wedge5
description: five-robot wedge (l-psi and l-l followers) passing one obstacle
seed: 1
simulation:
  dt: 0.01
  duration: 80
world:
  target: [8.0, 0.0]
  arrival_radius: 0.02
  obstacles:
    - {name: o1, type: circle, center: [4.0, -0.5], radius: 0.3}
robot_defaults:
  radius: 0.05
  head_offset: 0.05
  wheel_separation: 0.1
  limits: {v_max: 0.5, omega_max: 4.0, wheel_speed_max: 0.6}
robots:
  - {name: r1, pose_deg: [0.0, 0.0, 0.0]}
  - {name: r2, pose: setpoints}
  - {name: r3, pose: setpoints}
  - {name: r4, pose: setpoints}
  - {name: r5, pose: setpoints}
leader:
  reference: {type: limit_cycle, r_v: 0, speed: 0.2}
  tracking: {type: kanayama, k1: 2.0, k2: 25.0, k3: 10.0}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.4, psi_deg: 225, k_l: 2, k_psi: 2}}
    - {robot: r3, leaders: [r1], law: {type: separation_bearing, l: 0.4, psi_deg: 135, k_l: 2, k_psi: 2}}
    - {robot: r4, leaders: [r2], law: {type: separation_bearing, l: 0.4, psi_deg: 225, k_l: 2, k_psi: 2}}
    - {robot: r5, leaders: [r1, r3], law: {type: separation_separation, l_a: 0.75, l_b: 0.4, k_a: 2, k_b: 2}}
