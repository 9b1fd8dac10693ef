# Beyond the paper: the cluster limit cycle (docs/cluster_limit_cycle.md)
# beside the paper's limit cycle, Khatib's potential field and OMPL
# RRTConnect, on the four families of baselines.yaml with the same parameters
# (same suite seed, so the same worlds and episode seeds), and on start-target
# pairs drawn on the two shipped occupancy maps (experiments/maps/, the map
# family: free and connected for a disc of 1.25 r_f, 3 to 9 m apart in a
# straight line, the leader facing the target; docs/maps.md).
name: beyond_paper
description: Paper's limit cycle vs the cluster limit cycle vs potential field vs OMPL RRTConnect, four families and two maps, 50 seeds each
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
  - name: limit_cycle_cluster
    description: the limit cycle with clusters (overlapping avoidance circles, concave shapes) as one enclosing cycle
    reference: {type: limit_cycle, r_v: 0, speed: 0.2, cluster: true}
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
  - {name: office, type: map, map: ../maps/office.yaml, seeds: 50, min_distance: 3, max_distance: 9}
  - {name: warehouse, type: map, map: ../maps/warehouse.yaml, seeds: 50, min_distance: 3, max_distance: 9}
