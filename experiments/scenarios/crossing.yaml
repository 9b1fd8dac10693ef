# An obstacle that crosses the formation's path (issue 15): a disc of
# radius 0.15 m patrols a circle of radius 0.15 m about (3, 0), on the
# leader's straight line to the target, going round every 6.3 s, so the
# line from the start to the target is crossed again and again.
#
# The paper's limit cycle plans on the world at t = 0 (README "Moving
# obstacles"): its cycle is centred where the disc is at the start, and r_v
# = 0.9 m is chosen to hold the whole patrol (0.3 m from that centre, plus
# the disc's 0.15 m, the formation's radius and a margin), so the formation
# passes with no collision. With the leader on a straight line,
#   lcform run experiments/scenarios/crossing.yaml --set 'leader.reference={type: line, speed: 0.2}'
# the formation drives into the patrol and collides.
name: crossing
description: An obstacle on a circular patrol across the formation's path; the paper's formation and limit cycle
seed: 1
simulation:
  dt: 0.01
  duration: 80
  integrator: rk4
  record_every: 1
  settling_time: 2.0
world:
  target: [6.0, 0.0]
  arrival_radius: 0.05
  obstacles:
    - name: patrol
      type: circle
      center: [3.15, 0.0]
      radius: 0.15
      motion: {type: circle, center: [3.0, 0.0], radius: 0.15, angular_speed: 1.0}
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
  reference: {type: limit_cycle, r_v: 0.9, speed: 0.2, release_angle_deg: 2.0}
  tracking: {type: kanayama, k1: 2.0, k2: 25.0, k3: 10.0}
formation:
  preset: SB12C_SB13SB23C
  l12: 0.2
  psi12_deg: 260
  l13: 0.2
  l23: 0.2
  k_l: 2.0
  k_psi: 2.0
