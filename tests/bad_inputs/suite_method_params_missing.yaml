# a method's params: file that does not exist
name: bad_suite
seed: 7
base_scenario: ../../experiments/scenarios/paper.yaml
methods:
  - name: tuned
    reference: {type: limit_cycle}
    params: no_such_tuned.yaml
families:
  - {type: single_obstacle, seeds: 1}
