# a tuning name that would escape out/
name: "../victim"
seed: 7
backend: {type: ceres, max_iterations: 5}
parameters:
  - {key: leader.tracking.k1, min: 0.2, max: 10}
train:
  scenarios: [../../experiments/scenarios/paper.yaml]
test:
  scenarios: [../../experiments/scenarios/paper_ccw.yaml]
cost:
  tracking: 1.0
  formation: 1.0
