# A small suite for tests and a quick look: the three methods on the four
# families, two seeds each (24 episodes, a few seconds).
name: smoke
description: Smoke test - three methods, four families, two seeds
seed: 7
reproducible: true
base_scenario: ../scenarios/paper.yaml
set:
  - simulation.duration=60
  # A planned path may lead away from the target for a while (round a wall):
  # judge "no progress" over 30 s rather than the default 10 s.
  - simulation.stuck_window=30
plot_seeds: 1
methods:
  - name: limit_cycle
    reference: {type: limit_cycle, r_v: 0}
  - name: potential_field
    reference: {type: potential_field}
  - name: ompl_path
    reference: {type: ompl_path, iterations: 3000}
families:
  - {type: single_obstacle, seeds: 2}
  - {type: disc_field, seeds: 2, density: 0.25}
  - {type: corridor, seeds: 2}
  - {type: u_trap, seeds: 2, depth: 1.0}
