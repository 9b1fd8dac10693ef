# The baseline comparison: the paper's limit-cycle method against Khatib's
# potential field and an OMPL RRTConnect path, on the four scenario families,
# 50 seeds each (600 episodes). Reproducible mode: OMPL plans to an
# iteration budget with the episode seed, so every number but the timing
# columns repeats run to run and for any --jobs.
#
# The base is the paper's scenario (three robots, SB12C & SB13SB23C, l = 0.2 m,
# 0.2 m/s, Kanayama tracking); each family replaces its obstacles, start
# and target. The limit cycle uses the automatic r_v (formation radius +
# obstacle radius + 0.1 m) rather than the paper's fixed 1 m, which would
# close every passage narrower than 2 m.
name: baselines
description: Limit cycle vs potential field vs OMPL RRTConnect on four scenario families, 50 seeds each
seed: 20240601
reproducible: true
base_scenario: ../scenarios/paper.yaml
set:
  - simulation.duration=90
  # A planned path may lead away from the target for a while (round a wall):
  # judge "no progress" over 30 s rather than the default 10 s.
  - simulation.stuck_window=30
plot_seeds: 3
methods:
  - name: limit_cycle
    description: the paper's limit-cycle field (Kim & Kim 2003), automatic r_v
    reference: {type: limit_cycle, r_v: 0, speed: 0.2}
  - name: potential_field
    description: Khatib's artificial potential field
    reference: {type: potential_field, speed: 0.2}
  - name: ompl_path
    description: OMPL RRTConnect path in R^2 on the inflated world, rounded corners, tracked
    reference: {type: ompl_path, speed: 0.2, iterations: 5000}
families:
  - {type: single_obstacle, seeds: 50, radius: 0.3}
  - {type: disc_field, seeds: 50, density: 0.25}
  - {type: corridor, seeds: 50}          # gap: 4 r_f = 1.198 m (the default)
  - {type: u_trap, seeds: 50, depth: 1.0}
