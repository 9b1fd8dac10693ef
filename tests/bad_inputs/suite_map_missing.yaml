# a map family whose map file does not exist
name: bad_suite
seed: 7
base_scenario: ../../experiments/scenarios/paper.yaml
set:
  - simulation.duration=60
methods:
  - name: limit_cycle
    reference: {type: limit_cycle, r_v: 0}
families:
  - {name: floor, type: map, map: maps/no_such_map.yaml, seeds: 1}
