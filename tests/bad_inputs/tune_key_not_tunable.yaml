# a key that names no tunable option of a strategy (the control period)
name: bad_tuning
seed: 7
backend: {type: ceres, max_iterations: 5}
parameters:
  - {key: simulation.dt, min: 0.005, max: 0.02}
train:
  scenarios: [../../experiments/scenarios/paper.yaml]
test:
  scenarios: [../../experiments/scenarios/paper.yaml]
cost:
  tracking: 1.0
  formation: 1.0
