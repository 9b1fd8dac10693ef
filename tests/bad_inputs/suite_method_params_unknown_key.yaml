# a method's params: file (a tuned.yaml) with a key the scenario does not have
name: bad_suite
seed: 7
base_scenario: ../../experiments/scenarios/paper.yaml
methods:
  - name: tuned
    reference: {type: limit_cycle}
    params: params_unknown_key.yaml
families:
  - {type: single_obstacle, seeds: 1}
