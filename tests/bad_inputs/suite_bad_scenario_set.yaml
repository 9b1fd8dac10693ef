# a scenario override with a zero time step
name: bad_suite
seed: 7
base_scenario: ../../experiments/scenarios/paper.yaml
set:
  - simulation.dt=0
methods:
  - name: limit_cycle
    reference: {type: limit_cycle, r_v: 0}
families:
  - {type: single_obstacle, seeds: 1}
