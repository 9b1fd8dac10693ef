# The paper's formation on the office floor map (experiments/maps/office.yaml,
# 24 x 16 m at 0.05 m/cell): from the corridor's west end to its east end,
# past three columns on the corridor's centre line. The map's blocked cells
# (occupied and unknown, and a frame round the image) are box obstacles;
# docs/maps.md. The limit cycle with clusters (cluster: true) goes round the
# columns, a full lap round the first two (it meets their cycles only past
# the point where the field meets the target direction: the paper's release
# rule); reached in 150 s. The potential field stops in front of the first
# column (its local minimum on the centre line); `ompl_path` reaches the
# target in 107 s. Try `--set leader.reference.type=potential_field`.
name: office
description: The paper's formation along the office floor's corridor, past three columns (ROS map_server map)
seed: 1
simulation:
  dt: 0.01
  duration: 300
  settling_time: 2.0
  stuck_window: 30   # a lap round a column takes about 21 s
world:
  map: ../maps/office.yaml
  target: [22.5, 8.0]
  arrival_radius: 0.05
robot_defaults:
  radius: 0.05
  head_offset: 0.05
  wheel_separation: 0.1
  limits: {v_max: 0.5, omega_max: 4.0, wheel_speed_max: 0.6}
robots:
  - {name: r1, pose_deg: [1.5, 8.0, 0.0]}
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
