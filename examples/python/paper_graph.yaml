# The paper's scenario (experiments/scenarios/paper.yaml) with its formation as a graph.
# The seed paper's simulation (its section 3, Figs. 7-10): a three-robot
# formation, topology SB12C & SB13SB23C (its Fig. 3c), goes round one
# obstacle by the limit-cycle method with r_v = 1 m and keeps
# l12 = l13 = l23 = 0.2 m and psi12 = 260 deg.
#
# What the paper leaves out, chosen here (equations.md section 6):
# - start: the leader at the origin heading along +x; the followers start on
#   their set-points with the leader's heading (pose: setpoints), robot 3
#   behind the pair (mirror: true), so the formation is exact from t = 0;
# - target (6, 0) m; one obstacle of radius 0.3 m at (3, -0.3) m, i.e. to
#   the RIGHT of the start-target line: its signed distance d_Q = +0.3 m > 0,
#   so the formation passes it clockwise (seed Remark 1);
# - head offset d = 0.05 m, footprint radius 0.05 m, wheel separation 0.1 m;
# - reference speed 0.2 m/s, control period dt = 0.01 s;
# - Kanayama gains k1 = 2 1/s, k2 = 25 1/m^2, k3 = 10 1/m (critical damping,
#   k3 = 2 sqrt(k2)); formation gains k = 2 1/s;
# - limits of small differential-drive robots (none binds after the start).
# With r_v = 1 m the formation (about 0.3 m across) keeps more than 0.4 m
# from the obstacle's surface all the way round.
name: paper_graph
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
  tracking: {type: kanayama, k1: 2.0, k2: 25.0, k3: 10.0}
formation:
  # The preset SB12C_SB13SB23C written as its graph, so that a test can swap
  # robot 2's law for the same law written in Python.
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 260, k_l: 2.0, k_psi: 2.0}}
    - {robot: r3, leaders: [r1, r2], law: {type: separation_separation, l_a: 0.2, l_b: 0.2, k_a: 2.0, k_b: 2.0}}
