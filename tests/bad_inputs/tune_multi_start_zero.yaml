# multi_start below 1
name: bad_tuning
seed: 7
backend: {type: ceres, max_iterations: 5}
multi_start: 0
parameters:
  - {key: leader.tracking.k1, min: 0.5, max: 3.0}
train:
  scenarios: [../../experiments/scenarios/paper.yaml]
test:
  scenarios: [../../experiments/scenarios/paper.yaml]
cost:
  tracking: 1.0
  formation: 1.0
