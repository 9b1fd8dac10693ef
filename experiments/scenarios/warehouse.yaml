# The paper's formation on the warehouse map (experiments/maps/warehouse.yaml,
# 30 x 20 m at 0.05 m/cell, a PNG): from the west wall along the cross aisle
# and up into the aisle between the third and fourth rack rows. The map's
# blocked cells are box obstacles (docs/maps.md). The limit cycle (clusters
# on; nothing here merges: no two avoidance circles overlap across a 2.6 m
# aisle) reaches the target in 69 s; the potential field turns into the first
# aisle and stops in it (a local minimum), and ompl_path's RRTConnect path
# leads away south for more than the 30 s stuck window.
name: warehouse
description: The paper's formation from the cross aisle into a rack aisle of the warehouse (ROS map_server map)
seed: 1
simulation:
  dt: 0.01
  duration: 300
  settling_time: 2.0
  stuck_window: 30   # a lap round a column takes about 21 s
world:
  map: ../maps/warehouse.yaml
  target: [12.5, 15.0]
  arrival_radius: 0.05
robot_defaults:
  radius: 0.05
  head_offset: 0.05
  wheel_separation: 0.1
  limits: {v_max: 0.5, omega_max: 4.0, wheel_speed_max: 0.6}
robots:
  - {name: r1, pose_deg: [1.5, 10.5, 0.0]}
  - {name: r2, pose: setpoints}
  - {name: r3, pose: setpoints, mirror: true}
leader:
  reference: {type: limit_cycle, r_v: 0, speed: 0.2, cluster: true}
  tracking: {type: kanayama, k1: 2.0, k2: 25.0, k3: 10.0}
formation:
  preset: SB12C_SB13SB23C
  l12: 0.2
  psi12_deg: 260
  l13: 0.2
  l23: 0.2
  k_l: 2.0
  k_psi: 2.0
