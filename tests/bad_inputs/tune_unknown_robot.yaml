# a follower addressed by a robot name that the scenario does not have
name: bad_tuning
seed: 7
backend: {type: ceres, max_iterations: 5}
parameters:
  - {key: 'formation.followers[r9].law.k_l', min: 0.2, max: 10}
train:
  scenarios: [../../experiments/scenarios/wedge5.yaml]
test:
  scenarios: [../../experiments/scenarios/wedge5.yaml]
cost:
  tracking: 1.0
  formation: 1.0
