# a key given twice in one map
name: bad_suite
seed: 7
seed: 8
base_scenario: ../../experiments/scenarios/paper.yaml
set:
  - simulation.duration=60
methods:
  - name: limit_cycle
    reference: {type: limit_cycle, r_v: 0}
  - name: potential_field
    reference: {type: potential_field}
families:
  - {type: single_obstacle, seeds: 3}
