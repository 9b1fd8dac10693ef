# 10^5 short episodes for the peak resident size of a long suite
# (benchmarks/README.md, "Long suites"): two methods on 50 000 seeds of the
# single-obstacle family, each run 1 s of simulated time (100 steps).
#   /usr/bin/time -v build/lcform compare benchmarks/suites/memory_1e5.yaml --no-plots -q --out out/memory_1e5
# (--seeds N for a shorter look; the figure in the README is for the file as it is.)
name: memory_1e5
description: 10^5 short episodes - two methods, one family, 50 000 seeds, 1 s each
seed: 11
reproducible: true
base_scenario: ../../experiments/scenarios/paper.yaml
set:
  - simulation.duration=1
  - simulation.settling_time=0.5   # within the duration (formation errors after it)
plot_seeds: 1
methods:
  - name: limit_cycle
    reference: {type: limit_cycle, r_v: 0}
  - name: potential_field
    reference: {type: potential_field}
families:
  - {type: single_obstacle, seeds: 50000}
