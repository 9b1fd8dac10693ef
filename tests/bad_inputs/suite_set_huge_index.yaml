# a list index that overflows a long (was an uncaught std::out_of_range from stol)
name: bad_suite
seed: 7
base_scenario: ../../experiments/scenarios/paper.yaml
set:
  - "robots[99999999999999999999].pose=[0,0,0]"
methods:
  - name: limit_cycle
    reference: {type: limit_cycle, r_v: 0}
  - name: potential_field
    reference: {type: potential_field}
families:
  - {type: single_obstacle, seeds: 3}
