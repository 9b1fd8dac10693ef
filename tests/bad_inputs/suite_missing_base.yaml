# the base scenario file does not exist
name: bad_suite
seed: 7
base_scenario: no_such_scenario.yaml
set:
  - simulation.duration=60
methods:
  - name: limit_cycle
    reference: {type: limit_cycle, r_v: 0}
families:
  - {type: single_obstacle, seeds: 1}
