# The vortex field against lcform's three built-in methods (the paper's limit
# cycle, the potential field, an OMPL path), every method with this example's
# formation (scenario.yaml: robot 2 on the saturated l-psi law), on two of
# lcform's scenario families, three seeds each (24 episodes, a few seconds).
#
#   lcform compare suite.yaml --plugin build/libexternal_strategy.so --out out/compare
plugins: [build/libexternal_strategy.so]
name: external_strategy
description: vortex field against the limit cycle, the potential field and OMPL
seed: 11
reproducible: true
base_scenario: scenario.yaml
set:
  - simulation.duration=60
methods:
  - name: vortex_field
    reference: {type: vortex_field, speed: 0.2}
  - name: limit_cycle
    reference: {type: limit_cycle, r_v: 0, speed: 0.2}
  - name: potential_field
    reference: {type: potential_field, speed: 0.2}
  - name: ompl_path
    reference: {type: ompl_path, iterations: 3000, speed: 0.2}
families:
  - {type: single_obstacle, seeds: 3}
  - {type: disc_field, seeds: 3, density: 0.2}
