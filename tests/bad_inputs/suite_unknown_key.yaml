# unknown key 'familes' (and so no families)
name: bad_suite
seed: 7
base_scenario: ../../experiments/scenarios/paper.yaml
set:
  - simulation.duration=60
methods:
  - name: limit_cycle
    reference: {type: limit_cycle, r_v: 0}
familes:
  - {type: single_obstacle, seeds: 1}
