// A family of scenarios made from one base scenario by seeded random
// offsets: its obstacles, the leader's start and the followers moved by
// stated amounts. The one generator of such families: `lcform compare`'s
// `perturbed` family and the tuner's training and test families
// (tuning/src/scenario_set.cpp) call it.
//
// Contract of perturbed_scenario_yaml (what a caller may rely on):
// - Input: a scenario as YAML text and the overrides to apply to it first
//   (as --set does), the offsets, a seed, and the LoadOptions (without
//   overrides) used for the loads it needs on the way; its check_reference
//   says whether a reference generator's own set-up check applies there.
// - Random draws: one SplitMix64 stream seeded with `seed` (state = seed; each
//   draw adds 0x9E3779B97F4A7C15 and mixes), each draw mapped to [0, 1) by its
//   top 53 bits and to [-w, w] by w (2u - 1); no <random> distribution, whose
//   output the standard leaves to the library, so a seed gives the same
//   scenario on every machine. Draw order: for each obstacle in file order
//   dx, dy (one offset for the whole obstacle); then the leader's dx, dy,
//   dtheta; then for each follower in robot order dx, dy, dtheta. The number
//   of draws does not depend on the offsets (a zero offset still draws).
// - Obstacles: a circle's or box's `center` moved by (dx, dy) (a box keeps its
//   angle), a polygon's every vertex moved by (dx, dy), uniform in
//   [-obstacle_offset, obstacle_offset] each. The target is not moved.
// - Leader: `pose: [x + dx, y + dy, wrap(theta + dtheta)]` (`pose_deg` removed),
//   dx, dy in [-start_offset, start_offset] [m], dtheta in
//   [-start_heading_deg, start_heading_deg] [deg, written in rad].
// - Followers: first placed as the loader places them about the moved leader
//   (`pose: setpoints` resolved), then moved by dx, dy in
//   [-follower_offset, follower_offset] and dtheta in
//   [-follower_heading_deg, follower_heading_deg], and written as an explicit
//   `pose:` (`pose_deg` and `mirror` removed). A follower given an explicit
//   pose in the base is moved off that pose.
// - Numbers are written with 17 significant digits (the drawn value exactly).
// - Output: the perturbed scenario's YAML text (overrides already applied),
//   NOT validated: the caller loads it with its own options and decides what
//   a failure means (the tuner: an error naming the seed; compare: a world to
//   redraw). Throws ScenarioError when the base with its overrides, or the
//   base with only the leader moved, does not load.
// Units: metres, degrees where the name says so (written as radians).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lcform/core/registry.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/scenario_io.hpp"

namespace lcform {

/// Half-widths of the uniform offsets of a perturbed family.
struct ScenarioPerturbation {
  double obstacle_offset = 0.0;       // [m] each obstacle's centre (x and y)
  double start_offset = 0.0;          // [m] the leader's start position (x and y)
  double start_heading_deg = 0.0;     // [deg] the leader's start heading
  double follower_offset = 0.0;       // [m] followers' start positions off their set-points
  double follower_heading_deg = 0.0;  // [deg] followers' start headings
};

/// The base scenario `base_yaml` (named `file_name` in messages), with
/// `overrides` applied, perturbed as the header says for `seed`.
std::string perturbed_scenario_yaml(const std::string& base_yaml, const std::string& file_name,
                                    const std::vector<Override>& overrides, const ScenarioPerturbation& perturbation,
                                    std::uint64_t seed, const StrategyRegistry& registry,
                                    const LoadOptions& load = {});

}  // namespace lcform
