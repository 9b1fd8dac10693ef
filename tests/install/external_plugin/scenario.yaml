# The paper scenario (lcform's experiments/scenarios/paper.yaml) with this
# project's tracking controller; zeta = 1 gives the paper's k3 = 10.
plugins: [build/libdamped_kanayama.so]
name: external
description: Seed paper, section 3 - SB12C & SB13SB23C round one obstacle, clockwise
seed: 1
simulation:
  dt: 0.01
  duration: 80
  integrator: rk4
  record_every: 1
  settling_time: 2.0
world:
  target: [6.0, 0.0]
  arrival_radius: 0.02
  obstacles:
    - {name: obstacle, type: circle, center: [3.0, -0.3], radius: 0.3}
robot_defaults:
  radius: 0.05
  head_offset: 0.05
  wheel_separation: 0.1
  limits: {v_max: 0.5, omega_max: 4.0, wheel_speed_max: 0.6}
robots:
  - {name: r1, pose_deg: [0.0, 0.0, 0.0]}
  - {name: r2, pose: setpoints}
  - {name: r3, pose: setpoints, mirror: true}
leader:
  reference: {type: limit_cycle, r_v: 1.0, speed: 0.2, release_angle_deg: 2.0}
  tracking: {type: damped_kanayama, k1: 2.0, k2: 25.0, zeta: 1.0}
formation:
  preset: SB12C_SB13SB23C
  l12: 0.2
  psi12_deg: 260
  l13: 0.2
  l23: 0.2
  k_l: 2.0
  k_psi: 2.0
