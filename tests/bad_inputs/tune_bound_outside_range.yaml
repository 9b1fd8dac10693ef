# a bound outside the option's declared range (k1 > 0)
name: bad_tuning
seed: 7
backend: {type: ceres, max_iterations: 5}
parameters:
  - {key: leader.tracking.k1, min: -1.0, max: 3.0}
train:
  scenarios: [../../experiments/scenarios/paper.yaml]
test:
  scenarios: [../../experiments/scenarios/paper.yaml]
cost:
  tracking: 1.0
  formation: 1.0
