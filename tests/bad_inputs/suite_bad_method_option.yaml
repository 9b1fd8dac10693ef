# a method's generator option out of range (found by loading the episode)
name: bad_suite
seed: 7
base_scenario: ../../experiments/scenarios/paper.yaml
set:
  - simulation.duration=60
methods:
  - name: limit_cycle
    reference: {type: limit_cycle, r_v: -1}
families:
  - {type: single_obstacle, seeds: 1}
