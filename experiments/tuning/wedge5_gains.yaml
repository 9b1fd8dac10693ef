# Tunes the eleven gains of the five-robot wedge (experiments/scenarios/wedge5.yaml)
# under the README's example sensing faults: 2 mm / 0.5 deg pose noise, a
# 20 Hz camera, 50 ms latency. Every fault acts in tuning exactly as in a run;
# the noise is the same at every evaluation (common random numbers), so the
# cost is a deterministic function of the gains. Followers are addressed by
# robot name. Three perturbed training scenarios, three held out.
#
#   lcform tune experiments/tuning/wedge5_gains.yaml --out out/wedge5_gains
#   lcform tune experiments/tuning/wedge5_gains.yaml --set backend.type=nlopt --set backend.algorithm=bobyqa
#   lcform run experiments/scenarios/wedge5.yaml --params out/wedge5_gains/tuned.yaml
name: wedge5_gains
seed: 11
horizon_tail: 3.0
backend:
  type: ceres
  algorithm: levenberg_marquardt
  max_iterations: 30
  max_evaluations: 600
parameters:
  - {key: leader.tracking.k1, min: 0.2, max: 10}
  - {key: leader.tracking.k2, min: 1.0, max: 100}
  - {key: leader.tracking.k3, min: 0.5, max: 30}
  - {key: 'formation.followers[r2].law.k_l', min: 0.2, max: 10}
  - {key: 'formation.followers[r2].law.k_psi', min: 0.2, max: 10}
  - {key: 'formation.followers[r3].law.k_l', min: 0.2, max: 10}
  - {key: 'formation.followers[r3].law.k_psi', min: 0.2, max: 10}
  - {key: 'formation.followers[r4].law.k_l', min: 0.2, max: 10}
  - {key: 'formation.followers[r4].law.k_psi', min: 0.2, max: 10}
  - {key: 'formation.followers[r5].law.k_a', min: 0.2, max: 10}
  - {key: 'formation.followers[r5].law.k_b', min: 0.2, max: 10}
train:
  family: {base: ../scenarios/wedge5.yaml, seeds: [1, 2, 3], obstacle_offset: 0.3, start_offset: 0.2,
           start_heading_deg: 20, follower_offset: 0.04, follower_heading_deg: 15}
  set: ['faults={sensing: {pose_noise_std: {position: 0.002, heading_deg: 0.5}, rate: 20, latency: 0.05}}']
test:
  family: {base: ../scenarios/wedge5.yaml, seeds: [101, 102, 103], obstacle_offset: 0.3, start_offset: 0.2,
           start_heading_deg: 20, follower_offset: 0.04, follower_heading_deg: 15}
  set: ['faults={sensing: {pose_noise_std: {position: 0.002, heading_deg: 0.5}, rate: 20, latency: 0.05}}']
cost:
  # Each term is divided by its value at the initial gains on the training set
  # (or by its scale below): a weight is the term's share of the cost there.
  tracking: 1.0
  formation: 1.0
  effort: 0.01
  limit_violation: 1.0
  clearance_barrier: 1.0
  safety_distance: 0.2
  scales:
    clearance_barrier: 1.0e-4  # (1 cm)^2 of mean depth below the safety distance
