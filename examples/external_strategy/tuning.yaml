# Tunes the saturated l-psi law's gains k_l, k_psi of robot 2
# (scenario.yaml) over two perturbed copies of the scenario, held out on two
# others. The law is written on the scalar template and the vortex field
# ignores the leader's pose, so both gains get exact derivatives: the run is
# differentiated on ceres::Jet (the report says "exact derivatives").
#
#   lcform tune tuning.yaml --plugin build/libexternal_strategy.so --out out/tune
plugins: [build/libexternal_strategy.so]
name: external_strategy_gains
seed: 5
horizon_tail: 2.0            # [s] simulated after the reference arrives
backend: {type: ceres, algorithm: levenberg_marquardt, max_iterations: 10}
parameters:
  - {key: 'formation.followers[r2].law.k_l', min: 0.2, max: 10}     # [1/s]
  - {key: 'formation.followers[r2].law.k_psi', min: 0.2, max: 10}   # [1/s]
train:
  family: {base: scenario.yaml, seeds: [1, 2], obstacle_offset: 0.2, start_offset: 0.1,
           start_heading_deg: 10, follower_offset: 0.1, follower_heading_deg: 15}
test:
  family: {base: scenario.yaml, seeds: [101, 102], obstacle_offset: 0.2, start_offset: 0.1,
           start_heading_deg: 10, follower_offset: 0.1, follower_heading_deg: 15}
cost:
  tracking: 0.0              # off: the leader's gains are not tuned here
  formation: 1.0             # every constraint's error^2, time mean [m^2]
  effort: 0.01               # wheel speeds^2, time mean
  limit_violation: 1.0       # commanded wheel speed above the limits, squared hinge
  scales:
    limit_violation: 1.0e-4  # (1 cm/s)^2 of mean excess wheel speed
