# Tunes the paper scenario's gains (experiments/scenarios/paper.yaml): the
# leader's Kanayama gains k1, k2, k3 (docs/equations.md section 2) and the
# formation preset's k_l, k_psi (docs/equations.md section 4), over a training
# family of four perturbed paper scenarios, and reports the cost on a
# held-out family of four others (distinct seeds).
#
# Family: every obstacle moved by up to +-0.3 m, the leader's start by up to
# +-0.2 m and +-20 deg (so it starts off the reference's heading and the
# tracking gains act), the followers by up to +-4 cm and +-15 deg off their
# set-points (so the formation gains act). The hand-picked gains of
# paper.yaml are the starting point.
#
#   lcform tune experiments/tuning/paper_gains.yaml --out out/paper_gains
#   lcform tune experiments/tuning/paper_gains.yaml --set backend.type=nlopt --set backend.algorithm=bobyqa
name: paper_gains
seed: 7
horizon_tail: 3.0            # [s] simulated after the reference arrives
backend:
  type: ceres                # or nlopt (--set backend.type=nlopt)
  algorithm: levenberg_marquardt   # nlopt: bobyqa | sbplx | cobyla | crs2_lm | isres | direct_l
  max_iterations: 30         # ceres
  max_evaluations: 400       # nlopt
parameters:
  - {key: leader.tracking.k1, min: 0.2, max: 10}    # [1/s]
  - {key: leader.tracking.k2, min: 1.0, max: 100}   # [1/m^2]
  - {key: leader.tracking.k3, min: 0.5, max: 30}    # [1/m]
  - {key: formation.k_l, min: 0.2, max: 10}         # [1/s], every distance error of the preset
  - {key: formation.k_psi, min: 0.2, max: 10}       # [1/s], the bearing error of robot 2
train:
  family: {base: ../scenarios/paper.yaml, seeds: [1, 2, 3, 4], obstacle_offset: 0.3, start_offset: 0.2,
           start_heading_deg: 20, follower_offset: 0.04, follower_heading_deg: 15}
test:
  family: {base: ../scenarios/paper.yaml, seeds: [101, 102, 103, 104], obstacle_offset: 0.3, start_offset: 0.2,
           start_heading_deg: 20, follower_offset: 0.04, follower_heading_deg: 15}
cost:
  # Each term is divided by its value at the initial gains on the training set
  # (or by its scale below), so a weight is the term's share of the cost there.
  tracking: 1.0              # leader's e1^2 + e2^2, time mean [m^2]
  formation: 1.0             # every constraint's error^2, bearings as arcs at l_d, time mean [m^2]
  effort: 0.01               # wheel speeds^2, time mean (nearly constant: the reference fixes the speed)
  limit_violation: 1.0       # commanded wheel speed, |v|, r|omega| above the limits, squared hinge
  clearance_barrier: 1.0     # clearance below safety_distance, squared hinge
  safety_distance: 0.3       # [m]
  time_to_target: 0.0        # off: the leader follows the reference, which fixes its arrival
  scales:                    # zero at the initial gains: the size of violation that costs as much as the weight
    limit_violation: 1.0e-4  # (1 cm/s)^2 of mean excess wheel speed
    clearance_barrier: 1.0e-4  # (1 cm)^2 of mean depth below the safety distance
