# no methods
name: bad_suite
seed: 7
base_scenario: ../../experiments/scenarios/paper.yaml
set:
  - simulation.duration=60
families:
  - {type: single_obstacle, seeds: 1}
