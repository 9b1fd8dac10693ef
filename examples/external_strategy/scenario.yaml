# The seed paper's scenario (lcform's share/lcform/scenarios/paper.yaml: three
# robots round one obstacle to the target) with this example's strategies:
# the leader's reference is the vortex field (vortex_field.hpp), robot 2 keeps
# its place by the saturated l-psi law (saturated_bearing.hpp); robot 3 keeps
# the paper's l-l law to both. The followers start on their set-points
# (tuning.yaml's families start them off, so that the saturation acts).
#
#   lcform run scenario.yaml --plugin build/libexternal_strategy.so
plugins: [build/libexternal_strategy.so]
name: external_strategy
description: Paper scenario with the vortex field and the saturated l-psi law (external plugin)
seed: 1
simulation:
  dt: 0.01
  duration: 80
  integrator: rk4
  settling_time: 4.0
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
  reference: {type: vortex_field, speed: 0.2, k_vortex: 2.0, rho0: 0.6}
  tracking: {type: kanayama, k1: 2.0, k2: 25.0, k3: 10.0}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: saturated_bearing, l: 0.2, psi_deg: 260, k_l: 2.0, k_psi: 2.0,
                                       l_saturation: 0.05, psi_saturation_deg: 20}}
    - {robot: r3, leaders: [r1, r2], law: {type: separation_separation, l_a: 0.2, l_b: 0.2, k_a: 2.0, k_b: 2.0}}
