// The catalogue of bad inputs (tests/bad_inputs/): one small scenario, suite
// or tuning file per case, each with the key and the kind of the first error
// it gets. The wording of a message is free to change; the file, the key and
// the kind are not. Every file is also given to `lcform validate` and to the
// command that would run it: each exits non-zero and writes nothing.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/commands.hpp"
#include "lcform/experiments/compare_suite.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/tuning/tuning_problem.hpp"
#include "lcform/tuning/tuning_spec.hpp"

namespace lcform {
namespace {

namespace fs = std::filesystem;

enum class Loader { scenario, suite, tuning, params };  // params: a --params file applied to paper.yaml

struct BadInput {
  const char* file;  // in tests/bad_inputs/
  Loader loader;
  const char* key;   // of the first issue
  ErrorKind kind;
  // The file the first issue is in when it is not `file` itself (a map
  // file that the scenario's world.map names); its message still names `file`.
  const char* in_file = nullptr;
  const char* reason = "";  // a part of the first issue's reason (issue 9's cases)
};

using K = ErrorKind;
constexpr Loader S = Loader::scenario;
constexpr Loader U = Loader::suite;
constexpr Loader T = Loader::tuning;
constexpr Loader P = Loader::params;

const std::vector<BadInput> kCatalogue = {
    // Form: YAML, keys, types.
    {"scn_malformed.yaml", S, "", K::syntax},
    {"scn_not_a_map.yaml", S, "", K::wrong_type},
    {"scn_empty.yaml", S, "", K::wrong_type},
    {"scn_unknown_key.yaml", S, "simulaton", K::unknown_key},
    {"scn_unknown_option.yaml", S, "leader.tracking.k4", K::unknown_key},
    {"scn_unknown_strategy.yaml", S, "leader.reference.type", K::unknown_strategy},
    {"scn_wrong_type_dt.yaml", S, "simulation.dt", K::wrong_type},
    {"scn_wrong_type_target.yaml", S, "world.target", K::wrong_type},
    {"scn_wrong_type_map_key.yaml", S, "simulation", K::wrong_type},
    {"scn_wrong_type_robots.yaml", S, "robots", K::wrong_type},
    {"scn_missing_world.yaml", S, "world", K::missing_key},
    {"scn_missing_pose.yaml", S, "robots[0].pose", K::missing_key},
    {"scn_missing_radius.yaml", S, "world.obstacles[0].radius", K::missing_key},
    {"scn_missing_tracking.yaml", S, "leader.tracking", K::missing_key},
    {"scn_missing_law_type.yaml", S, "formation.followers[0].law.type", K::missing_key},
    // Numbers: NaN, infinite, non-positive.
    {"scn_nan_dt.yaml", S, "simulation.dt", K::out_of_range},
    {"scn_inf_target.yaml", S, "world.target[0]", K::out_of_range},
    {"scn_nan_gain.yaml", S, "leader.tracking.k1", K::out_of_range},
    {"scn_zero_dt.yaml", S, "simulation.dt", K::out_of_range},
    {"scn_negative_duration.yaml", S, "simulation.duration", K::out_of_range},
    {"scn_negative_obstacle_radius.yaml", S, "world.obstacles[0].radius", K::out_of_range},
    {"scn_zero_robot_radius.yaml", S, "robots[0].radius", K::out_of_range},
    {"scn_negative_head_offset.yaml", S, "robot_defaults.head_offset", K::out_of_range},
    {"scn_zero_box_side.yaml", S, "world.obstacles[0].size", K::out_of_range},
    {"scn_polygon_self_intersecting.yaml", S, "world.obstacles[0].points", K::infeasible},
    // Maps (world.map): the file, its image, its keys.
    {"scn_map_missing.yaml", S, "world.map", K::io},
    {"scn_map_not_an_image.yaml", S, "image", K::io, "maps/not_an_image.yaml"},
    {"scn_map_zero_resolution.yaml", S, "resolution", K::out_of_range, "maps/zero_resolution.yaml"},
    // The start and the target.
    {"scn_robot_in_obstacle.yaml", S, "robots[0].pose", K::infeasible},
    {"scn_robots_overlap.yaml", S, "robots[1].pose", K::infeasible},
    // Footprints that touch (clearance 1.4e-17 m, at most kTouchingClearance) are refused like overlaps.
    {"scn_robots_touch.yaml", S, "robots[1].pose", K::infeasible, nullptr, "robot 'r2' starts overlapping robot 'r1': clearance 1.388e-17 m"},
    {"scn_target_in_obstacle.yaml", S, "world.target", K::infeasible},
    {"scn_target_in_rv.yaml", S, "leader.reference", K::infeasible},
    {"scn_target_in_rv_auto.yaml", S, "leader.reference", K::infeasible},
    {"scn_target_in_rv_box.yaml", S, "leader.reference", K::infeasible},
    // The formation graph.
    {"scn_graph_self_loop.yaml", S, "formation.followers[0].leaders", K::infeasible},
    {"scn_graph_two_cycle.yaml", S, "formation.followers[0].leaders", K::infeasible},
    {"scn_graph_leader_after.yaml", S, "formation.followers[0].leaders", K::infeasible},
    {"scn_graph_unknown_leader.yaml", S, "formation.followers[0].leaders[0]", K::infeasible},
    {"scn_graph_wrong_arity.yaml", S, "formation.followers[0].leaders", K::infeasible},
    // Consensus laws (issue 17): cycles only among laws that need poses alone; every new key.
    {"scn_consensus_cycle_lpsi.yaml", S, "formation.followers[1].leaders", K::infeasible, nullptr,
     "the law of robot 'r3' ('separation_bearing') needs its leaders' commands of the same step"},
    {"scn_consensus_offsets_count.yaml", S, "formation.followers[0].leaders", K::infeasible, nullptr, "needs 1 leader(s), got 2"},
    {"scn_consensus_offsets_wrong_type.yaml", S, "formation.followers[0].law.offsets", K::wrong_type},
    {"scn_consensus_offsets_empty.yaml", S, "formation.followers[0].law.offsets", K::infeasible, nullptr, "one offset per neighbour"},
    {"scn_consensus_offset_nan.yaml", S, "formation.followers[0].law.offsets[0][0]", K::out_of_range},
    {"scn_consensus_frame_unknown.yaml", S, "formation.followers[0].law.frame", K::out_of_range},
    {"scn_consensus_feedforward_type.yaml", S, "formation.followers[0].law.feedforward", K::wrong_type},
    {"scn_consensus_k_negative.yaml", S, "formation.followers[0].law.k", K::out_of_range},
    {"scn_consensus_kdt.yaml", S, "formation.followers[0].law.k", K::infeasible, nullptr, "k dt deg"},
    {"scn_consensus_placed_from_later.yaml", S, "robots[1].pose", K::infeasible, nullptr, "comes after it"},
    // Set-points no geometry can meet; footprints on top of each other.
    {"scn_ll_unreachable.yaml", S, "formation.followers[1].law", K::infeasible},
    {"scn_ll_unreachable_preset.yaml", S, "formation.l23", K::infeasible},
    {"scn_ll_placement_impossible.yaml", S, "robots[2].pose", K::infeasible},
    {"scn_footprints_always_overlap.yaml", S, "formation.followers[0].law", K::infeasible},
    {"scn_footprints_overlap_placed.yaml", S, "formation.followers[1].law", K::infeasible},
    {"scn_footprints_touch_placed.yaml", S, "formation.followers[1].law", K::infeasible, nullptr,
     "robot 'r3's footprint on robot 'r1's: placed on them, its centre is 0.1 m from 'r1's, against the sum of their radii 0.1 m: clearance 1.388e-17 m"},
    // Gains: sign, and k dt of the sampled loop.
    {"scn_gain_negative.yaml", S, "leader.tracking.k2", K::out_of_range},
    {"scn_gain_zero.yaml", S, "formation.followers[0].law.k_psi", K::out_of_range},
    {"scn_gain_kdt_law.yaml", S, "formation.followers[0].law.k_l", K::out_of_range},
    {"scn_gain_kdt_preset.yaml", S, "formation.k_psi", K::out_of_range},
    {"scn_gain_kanayama_k1.yaml", S, "leader.tracking.k1", K::out_of_range},
    // Suite files.
    {"suite_malformed.yaml", U, "", K::syntax},
    {"suite_unknown_key.yaml", U, "familes", K::unknown_key},
    {"suite_missing_methods.yaml", U, "methods", K::missing_key},
    {"suite_wrong_type_seeds.yaml", U, "families[0].seeds", K::wrong_type},
    {"suite_zero_seeds.yaml", U, "families[0].seeds", K::out_of_range},
    {"suite_nan_path_every.yaml", U, "path_every", K::out_of_range},
    {"suite_unknown_reference.yaml", U, "methods[0].reference.type", K::unknown_strategy},
    {"suite_unknown_family.yaml", U, "families[0].type", K::out_of_range},
    {"suite_bad_method_option.yaml", U, "methods[0].reference.r_v", K::out_of_range},
    {"suite_bad_scenario_set.yaml", U, "simulation.dt", K::out_of_range},
    {"suite_map_key_list.yaml", U, "", K::wrong_type},
    {"suite_missing_base.yaml", U, "base_scenario", K::io},
    {"suite_map_missing.yaml", U, "families[0].map", K::io},
    // Tuning files.
    {"tune_malformed.yaml", T, "", K::syntax},
    {"tune_unknown_key.yaml", T, "paramters", K::unknown_key},
    {"tune_missing_cost.yaml", T, "cost", K::missing_key},
    {"tune_min_not_below_max.yaml", T, "parameters[0]", K::out_of_range},
    {"tune_nan_bound.yaml", T, "parameters[0].min", K::out_of_range},
    {"tune_wrong_type_seed.yaml", T, "seed", K::wrong_type},
    {"tune_bad_backend.yaml", T, "backend", K::out_of_range},
    {"tune_negative_weight.yaml", T, "cost", K::out_of_range},
    {"tune_map_key_list.yaml", T, "", K::wrong_type},
    {"tune_initial_outside.yaml", T, "parameters[0].initial", K::out_of_range},
    // Issue 9: strict reading (one document, no duplicate keys, numbers are numbers).
    {"scn_duplicate_key.yaml", S, "simulation.dt", K::syntax, nullptr, "given twice"},
    {"scn_two_documents.yaml", S, "", K::syntax, nullptr, "more than one YAML document"},
    {"scn_quoted_number.yaml", S, "simulation.settling_time", K::wrong_type, nullptr, "quoted"},
    {"scn_str_tag_number.yaml", S, "simulation.settling_time", K::wrong_type, nullptr, "!!str"},
    {"scn_number_beyond_double.yaml", S, "simulation.stuck_window", K::out_of_range, nullptr, "beyond the range of a double"},
    {"scn_seed_negative.yaml", S, "seed", K::wrong_type, nullptr, "2^64 - 1"},
    {"scn_seed_beyond_uint64.yaml", S, "seed", K::wrong_type, nullptr, "2^64 - 1"},
    {"suite_duplicate_key.yaml", U, "seed", K::syntax, nullptr, "given twice"},
    {"suite_two_documents.yaml", U, "", K::syntax, nullptr, "more than one YAML document"},
    {"suite_quoted_seeds.yaml", U, "families[0].seeds", K::wrong_type, nullptr, "quoted"},
    {"suite_seed_negative.yaml", U, "seed", K::wrong_type, nullptr, "2^64 - 1"},
    {"tune_duplicate_key.yaml", T, "cost.tracking", K::syntax, nullptr, "given twice"},
    {"tune_two_documents.yaml", T, "", K::syntax, nullptr, "more than one YAML document"},
    {"tune_quoted_number.yaml", T, "parameters[0].min", K::wrong_type, nullptr, "quoted"},
    // Issue 9: uncaught exceptions (a --set index beyond a long).
    {"suite_set_huge_index.yaml", U, "set[0]", K::out_of_range, nullptr, "too large"},
    {"tune_set_huge_index.yaml", T, "train.set[0]", K::out_of_range, nullptr, "too large"},
    // Issue 9: names that become paths, robot names.
    {"scn_name_escapes_out.yaml", S, "name", K::out_of_range, nullptr, "output folder"},
    {"suite_name_unsafe.yaml", U, "name", K::out_of_range, nullptr, "output folder"},
    {"tune_name_unsafe.yaml", T, "name", K::out_of_range, nullptr, "output folder"},
    {"scn_robot_name_empty.yaml", S, "robots[0].name", K::out_of_range, nullptr, "empty or blank"},
    {"scn_robot_name_blank.yaml", S, "robots[0].name", K::out_of_range, nullptr, "empty or blank"},
    {"scn_robot_name_newline.yaml", S, "robots[0].name", K::out_of_range, nullptr, "control characters"},
    // Issue 9: files that are not regular files; caps.
    {"suite_base_is_directory.yaml", U, "base_scenario", K::io, nullptr, "is a directory"},
    {"tune_scenario_is_directory.yaml", T, "train.scenarios[0]", K::io, nullptr, "is a directory"},
    // Issue 10: tuning by name, bounds, starts; the --params file.
    {"tune_key_not_tunable.yaml", T, "parameters[0].key", K::infeasible, nullptr, "names no tunable option"},
    {"tune_unknown_robot.yaml", T, "parameters[0].key", K::infeasible, nullptr, "no item named 'r9'"},
    {"tune_bound_outside_range.yaml", T, "parameters[0]", K::out_of_range, nullptr, "leaves the range"},
    {"tune_multi_start_zero.yaml", T, "multi_start", K::out_of_range, nullptr, "[1, 10000]"},
    {"params_unknown_key.yaml", P, "leader.trackin", K::unknown_key, nullptr, "did you mean 'tracking'"},
    {"suite_method_params_missing.yaml", U, "methods[0].params", K::io, nullptr, "no_such_tuned.yaml"},
    {"suite_method_params_unknown_key.yaml", U, "leader.trackin", K::unknown_key, "params_unknown_key.yaml", "did you mean 'tracking'"},
    {"suite_too_many_episodes.yaml", U, "families", K::out_of_range, nullptr, "episodes"},
    {"scn_record_too_large.yaml", S, "simulation.record_every", K::out_of_range, nullptr, "record_every"},
    {"scn_pose_huge.yaml", S, "robots[0].pose[0]", K::out_of_range, nullptr, "1000000"},
    {"scn_reference_speed_huge.yaml", S, "leader.reference.speed", K::out_of_range, nullptr, "1000 m/s"},
    {"scn_pose_noise_huge_list.yaml", S, "faults.sensing.pose_noise_std", K::infeasible, nullptr, "1 km"},
    // Issue 9: results that would look like the best.
    {"scn_settling_beyond_duration.yaml", S, "simulation.settling_time", K::out_of_range, nullptr, "longer than the duration"},
    {"scn_arrival_radius_1e308.yaml", S, "world.arrival_radius", K::out_of_range, nullptr, "1000000"},
    {"scn_arrival_radius_world.yaml", S, "world.arrival_radius", K::out_of_range, nullptr, "larger than the whole world"},
    {"scn_target_at_start.yaml", S, "world.target", K::infeasible, nullptr, "within the arrival radius"},
    {"scn_rv_inside_obstacle.yaml", S, "leader.reference", K::infeasible, nullptr, "not larger than obstacle 'o1's radius"},
    // Issue 15: moving obstacles, teams, safety filters.
    {"scn_motion_speed_inf.yaml", S, "world.obstacles[0].motion.speed", K::out_of_range},
    {"scn_motion_velocity_nan.yaml", S, "world.obstacles[0].motion.velocity[0]", K::out_of_range},
    {"scn_motion_one_waypoint.yaml", S, "world.obstacles[0].motion.points", K::infeasible, nullptr, "at least two points"},
    {"scn_motion_unknown_key.yaml", S, "world.obstacles[0].motion.sped", K::unknown_key, nullptr, "did you mean 'speed'"},
    {"scn_motion_unknown_type.yaml", S, "world.obstacles[0].motion.type", K::out_of_range, nullptr, "did you mean 'circle'"},
    {"scn_motion_circle_off_path.yaml", S, "world.obstacles[0].motion", K::infeasible},
    {"scn_teams_no_robots.yaml", S, "teams[1].robots", K::out_of_range, nullptr, "at least one robot"},
    {"scn_teams_shared_robot_name.yaml", S, "teams[1].robots[1].name", K::infeasible, nullptr, "unique across teams"},
    {"scn_teams_world_target.yaml", S, "world.target", K::infeasible, nullptr, "each team gives its own target"},
    {"scn_teams_leader_other_team.yaml", S, "teams[1].formation.followers[0].leaders[0]", K::infeasible, nullptr, "in team 'west'"},
    {"scn_filter_unknown.yaml", S, "robot_defaults.safety_filter.type", K::unknown_strategy, nullptr, "did you mean 'cbf'"},
    {"scn_filter_gain_negative.yaml", S, "robot_defaults.safety_filter.gain", K::out_of_range},
    // Formation schedules (issue 17).
    {"scn_schedule_not_a_list.yaml", S, "formation_schedule", K::wrong_type},
    {"scn_schedule_teams_top_level.yaml", S, "formation_schedule", K::infeasible, nullptr, "each team gives its own"},
    {"scn_schedule_at_and_on.yaml", S, "formation_schedule[0].on", K::infeasible, nullptr, "not both"},
    {"scn_schedule_no_trigger.yaml", S, "formation_schedule[0].at", K::missing_key},
    {"scn_schedule_unknown_event.yaml", S, "formation_schedule[0].on", K::out_of_range, nullptr, "no event 'corridor'"},
    {"scn_schedule_at_after_duration.yaml", S, "formation_schedule[0].at", K::out_of_range, nullptr, "never fire"},
    {"scn_schedule_dropout_no_robot.yaml", S, "formation_schedule[0].robot", K::missing_key},
    {"scn_schedule_robot_with_time.yaml", S, "formation_schedule[0].robot", K::infeasible, nullptr, "only applies with on: dropout"},
    {"scn_schedule_look_ahead_with_time.yaml", S, "formation_schedule[0].look_ahead", K::infeasible},
    {"scn_schedule_look_ahead_zero.yaml", S, "formation_schedule[0].look_ahead", K::out_of_range},
    {"scn_schedule_unknown_robot.yaml", S, "formation_schedule[0].setpoints.r9", K::infeasible, nullptr, "no robot named 'r9'"},
    {"scn_schedule_leader_setpoints.yaml", S, "formation_schedule[0].setpoints.r1", K::infeasible, nullptr, "leads the team"},
    {"scn_schedule_unknown_setpoint.yaml", S, "formation_schedule[0].setpoints.r2.k_l", K::unknown_key},
    {"scn_schedule_setpoint_range.yaml", S, "formation_schedule[0].setpoints.r2.l", K::out_of_range},
    {"scn_schedule_no_setpoints.yaml", S, "formation_schedule[0].setpoints", K::missing_key},
    {"scn_schedule_empty_setpoints.yaml", S, "formation_schedule[0].setpoints", K::wrong_type},
    {"scn_schedule_rate_zero.yaml", S, "formation_schedule[0].l_rate_max", K::out_of_range},
    {"scn_schedule_too_fast.yaml", S, "formation_schedule[0].l_rate_max", K::infeasible, nullptr, "cannot follow the transition"},
    {"scn_schedule_too_hard.yaml", S, "formation_schedule[0].l_accel_max", K::infeasible, nullptr, "accelerate"},
    {"scn_schedule_ll_no_triangle.yaml", S, "formation_schedule[0].setpoints.r3", K::infeasible, nullptr, "side of its leaders"},
    // A consensus law's offsets in a schedule (kRoleDisplacementSetpoint).
    {"scn_schedule_offsets_length.yaml", S, "formation_schedule[0].setpoints.r2.offsets", K::wrong_type, nullptr, "whole list of 2"},
    {"scn_schedule_offsets_text.yaml", S, "formation_schedule[0].setpoints.r2.offsets[0][1]", K::wrong_type},
    {"scn_schedule_offsets_l_psi.yaml", S, "formation_schedule[0].setpoints.r2.l", K::unknown_key},
    {"scn_schedule_offsets_too_fast.yaml", S, "formation_schedule[0].l_rate_max", K::infeasible, nullptr, "asks 0.5536 m/s"},
    // String stability (issue 17): the window's start.
    {"scn_string_stability_from_negative.yaml", S, "simulation.string_stability_from", K::out_of_range, nullptr, ">= 0"},
    {"scn_string_stability_from_beyond_duration.yaml", S, "simulation.string_stability_from", K::out_of_range, nullptr, "after the duration"},
    {"scn_string_stability_from_text.yaml", S, "simulation.string_stability_from", K::wrong_type},
    // A change that gives a new graph or preset: read and checked as formation: is.
    {"scn_schedule_graph_unknown_preset.yaml", S, "formation_schedule[0].preset", K::unknown_strategy, nullptr, "no formation preset named 'SB12C_SB99C'"},
    {"scn_schedule_graph_preset_size.yaml", S, "formation_schedule[0].preset", K::infeasible, nullptr, "is for 3 robots"},
    {"scn_schedule_graph_unknown_robot.yaml", S, "formation_schedule[0].followers[0].robot", K::infeasible, nullptr, "no robot named 'r9'"},
    {"scn_schedule_graph_no_law.yaml", S, "formation_schedule[0].followers[0].law", K::missing_key},
    {"scn_schedule_graph_wrong_arity.yaml", S, "formation_schedule[0].followers[0].leaders", K::infeasible, nullptr, "needs 2 leader(s)"},
    {"scn_schedule_graph_and_preset.yaml", S, "formation_schedule[0].followers", K::infeasible, nullptr, "not both"},
    {"scn_schedule_graph_cycle.yaml", S, "formation_schedule[0].followers[0].leaders", K::infeasible, nullptr, "cycle"},
    {"scn_schedule_graph_cycle_kept.yaml", S, "formation_schedule[0].followers[0].leaders", K::infeasible, nullptr, "'r3' follows 'r2'"},
    {"scn_schedule_graph_self_loop.yaml", S, "formation_schedule[0].followers[0].leaders", K::infeasible, nullptr, "follows itself"},
    {"scn_schedule_graph_leader_follows.yaml", S, "formation_schedule[0].followers[0].robot", K::infeasible, nullptr, "is the leader"},
    {"scn_schedule_graph_setpoints_same_robot.yaml", S, "formation_schedule[0].setpoints.r3", K::infeasible, nullptr, "new law"},
    {"scn_schedule_graph_gain.yaml", S, "formation_schedule[0].followers[0].law.k_l", K::out_of_range, nullptr, "must be <= 1"},
    {"scn_schedule_graph_too_fast.yaml", S, "formation_schedule[0].psi_rate_max_deg", K::infeasible, nullptr, "previous formation"},
    {"scn_schedule_graph_ll_no_triangle.yaml", S, "formation_schedule[0].followers", K::infeasible, nullptr, "side of its leaders"},
    {"scn_ompl_replan_period_neg.yaml", S, "leader.reference.replan_period", K::out_of_range},
    {"scn_ompl_replan_period_inf.yaml", S, "leader.reference.replan_period", K::out_of_range},
};

fs::path bad_dir() { return fs::path(LCFORM_SOURCE_DIR) / "tests/bad_inputs"; }
std::string paper_yaml() { return (fs::path(LCFORM_SOURCE_DIR) / "experiments/scenarios/paper.yaml").string(); }

/// Loads the file with its loader (a tuning file also resolves its
/// scenarios, as `lcform tune` does) and returns every issue.
std::vector<ScenarioIssue> issues_of(const BadInput& c) {
  const std::string path = (bad_dir() / c.file).string();
  try {
    switch (c.loader) {
      case Loader::scenario:
        load_scenario_file(path, experiments::strategies());
        break;
      case Loader::suite:
        experiments::load_suite_file(path, experiments::strategies());
        break;
      case Loader::tuning:
        tuning::build_problem(tuning::load_tuning_file(path), experiments::strategies());
        break;
      case Loader::params: {
        LoadOptions o;
        o.overrides = load_params_file(path);
        load_scenario_file(paper_yaml(), experiments::strategies(), o);
        break;
      }
    }
  } catch (const ScenarioError& e) {
    return e.issues();
  }
  return {};
}

TEST(BadInputs, EveryFileGetsItsErrorWithFileKeyAndKind) {
  for (const BadInput& c : kCatalogue) {
    SCOPED_TRACE(c.file);
    const std::vector<ScenarioIssue> issues = issues_of(c);
    ASSERT_FALSE(issues.empty()) << c.file << " was accepted";
    const ScenarioIssue& first = issues.front();
    EXPECT_EQ(first.key, c.key) << first.message();
    EXPECT_EQ(first.kind, c.kind) << first.message();
    if (c.in_file != nullptr) {
      EXPECT_NE(first.file.find(c.in_file), std::string::npos) << first.message();
    }
    EXPECT_NE(first.reason.find(c.reason), std::string::npos) << first.message();
    for (const ScenarioIssue& i : issues) {
      const bool in_named_file = i.file.find(c.file) != std::string::npos ||
                                 (c.in_file != nullptr && i.file.find(c.in_file) != std::string::npos);
      EXPECT_TRUE(in_named_file) << i.message();
      EXPECT_FALSE(i.reason.empty()) << i.message();
      const std::string m = i.message();
      EXPECT_NE(m.find(c.file), std::string::npos) << m;
      if (!i.key.empty()) {
        EXPECT_NE(m.find(i.key), std::string::npos) << m;
      }
    }
  }
}

TEST(BadInputs, EveryFileOfTheFolderIsInTheCatalogue) {
  std::set<std::string> listed;
  for (const BadInput& c : kCatalogue) listed.insert(c.file);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(bad_dir())) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    EXPECT_TRUE(listed.count(entry.path().filename().string())) << entry.path() << " has no row in kCatalogue";
  }
  EXPECT_EQ(files, static_cast<int>(kCatalogue.size()));
}

TEST(BadInputs, MessagesSayWhy) {
  const auto reason = [](const char* file) {
    for (const BadInput& c : kCatalogue)
      if (std::string(c.file) == file) return issues_of(c).front().reason;
    return std::string();
  };
  EXPECT_NE(reason("scn_unknown_key.yaml").find("did you mean 'simulation'"), std::string::npos);
  EXPECT_NE(reason("scn_graph_self_loop.yaml").find("follows itself"), std::string::npos);
  EXPECT_NE(reason("scn_graph_two_cycle.yaml").find("cycle"), std::string::npos);
  EXPECT_NE(reason("scn_target_in_rv.yaml").find("r_v"), std::string::npos);
  EXPECT_NE(reason("scn_gain_kdt_law.yaml").find("k dt"), std::string::npos);
  EXPECT_NE(reason("scn_ll_unreachable.yaml").find("d = 0.05"), std::string::npos);
  EXPECT_NE(reason("scn_polygon_self_intersecting.yaml").find("intersects itself"), std::string::npos);
  EXPECT_NE(reason("scn_map_missing.yaml").find("no such file"), std::string::npos);
  EXPECT_NE(reason("scn_map_not_an_image.yaml").find("not a PNG or binary PGM image"), std::string::npos);
  EXPECT_NE(reason("scn_map_zero_resolution.yaml").find("must be > 0"), std::string::npos);
  // One message for a base scenario that is a directory, not one per method and family.
  for (const BadInput& c : kCatalogue)
    if (std::string(c.file) == "suite_base_is_directory.yaml") {
      EXPECT_EQ(issues_of(c).size(), 1u);
    }
}

fs::path fresh_dir(const std::string& name) {
  const fs::path parent = fs::path(LCFORM_BINARY_DIR) / "test-output" / "bad-inputs" / name;
  fs::remove_all(parent);
  fs::create_directories(parent);
  return parent;
}

TEST(BadInputs, ValidateAndRunExitNonZeroAndWriteNothing) {
  const fs::path parent = fresh_dir("run");
  for (const BadInput& c : kCatalogue) {
    SCOPED_TRACE(c.file);
    const std::string path = (bad_dir() / c.file).string();
    std::ostringstream vout, verr;
    if (c.loader == Loader::params) {
      EXPECT_EQ(experiments::validate_command(paper_yaml(), {}, vout, verr, path), 2) << vout.str();
    } else {
      EXPECT_EQ(experiments::validate_command(path, {}, vout, verr), 2) << vout.str();
    }
    EXPECT_NE(verr.str().find(c.file), std::string::npos) << verr.str();
    const fs::path out = parent / fs::path(c.file).stem();
    if (c.loader == Loader::scenario || c.loader == Loader::params) {
      experiments::RunArgs args;
      args.scenario = c.loader == Loader::params ? paper_yaml() : path;
      if (c.loader == Loader::params) args.params = path;
      args.out = out.string();
      args.figures = false;
      std::ostringstream rout, rerr;
      EXPECT_EQ(experiments::run_command(args, rout, rerr), 2) << rerr.str();
      EXPECT_TRUE(rout.str().empty()) << rout.str();
    }
    EXPECT_FALSE(fs::exists(out)) << out;
  }
  EXPECT_TRUE(fs::is_empty(parent));
}

TEST(BadInputs, CompareAndTuneOnBadFilesExitNonZeroAndWriteNothing) {
  const fs::path lcform = fs::path(LCFORM_BINARY_DIR) / "lcform";
  if (!fs::exists(lcform)) GTEST_SKIP() << "lcform program not built";
  const fs::path parent = fresh_dir("commands");
  for (const BadInput& c : kCatalogue) {
    if (c.loader == Loader::scenario) continue;
    SCOPED_TRACE(c.file);
    if (c.loader == Loader::params) {
      // tune --params: the tuning problem's scenarios with the file's keys.
      const fs::path out = parent / fs::path(c.file).stem();
      const std::string command = lcform.string() + " tune '" + (fs::path(LCFORM_SOURCE_DIR) / "experiments/tuning/paper_gains.yaml").string() +
                                  "' --params '" + (bad_dir() / c.file).string() + "' --out '" + out.string() +
                                  "' --quiet >/dev/null 2>&1";
      const int status = std::system(command.c_str());
      ASSERT_TRUE(WIFEXITED(status));
      EXPECT_EQ(WEXITSTATUS(status), 2);
      EXPECT_FALSE(fs::exists(out)) << out;
      continue;
    }
    const fs::path out = parent / fs::path(c.file).stem();
    const std::string command = lcform.string() + (c.loader == Loader::suite ? " compare " : " tune ") + "'" +
                                (bad_dir() / c.file).string() + "' --out '" + out.string() + "' --quiet >/dev/null 2>&1";
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2);  // bad input: 2, never CLI11's codes or an abort
    EXPECT_FALSE(fs::exists(out)) << out;
  }
  EXPECT_TRUE(fs::is_empty(parent));
}

TEST(BadInputs, ShippedFilesValidate) {
  const fs::path root(LCFORM_SOURCE_DIR);
  for (const char* dir : {"experiments/scenarios", "experiments/suites", "experiments/tuning"}) {
    for (const auto& entry : fs::directory_iterator(root / dir)) {
      if (entry.path().extension() != ".yaml") continue;
      SCOPED_TRACE(entry.path().string());
      std::ostringstream out, err;
      EXPECT_EQ(experiments::validate_command(entry.path().string(), {}, out, err), 0) << err.str();
      EXPECT_NE(out.str().find("valid"), std::string::npos) << out.str();
    }
  }
}

// Set-points that only look impossible when d is forgotten: l runs from a
// leader's centre to a follower's head, so with l12 = 0.2 m and d = 0.05 m
// |p1 p2| may be anywhere in [0.15, 0.25] m, and r3's head 0.1 m from both
// r1 and r2 (|p1 p2| <= 0.2 m) is reachable.
TEST(BadInputs, SetPointsThatNeedTheHeadOffsetAreAccepted) {
  const std::string text = R"(name: uses_d
world: {target: [4.0, 0.0]}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: [-0.15, 0.0, 0]}
  - {name: r3, pose: [-0.2, 0.3, 0]}
leader:
  reference: {type: limit_cycle}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r3, leaders: [r1, r2], law: {type: separation_separation, l_a: 0.1, l_b: 0.1}}
)";
  EXPECT_NO_THROW(load_scenario_text(text, "uses_d.yaml", experiments::strategies()));
}

// The l-l change's margin is the follower's law's own det_min (declared with
// kRoleSingularMargin), not a copy of its default: new set-points l_a = l_b =
// 0.173 m leave a sine of 0.20 at r3's head with its leaders 0.344 m apart
// (docs/equations.md 17.4), above the default 0.05 and below a det_min of 0.3.
TEST(BadInputs, TheLlChangeMarginIsTheFollowersDetMin) {
  const std::string path = (bad_dir() / "scn_schedule_ll_no_triangle.yaml").string();
  LoadOptions loose;
  loose.overrides = {parse_override("formation_schedule[0].setpoints.r3.l_a=0.173"),
                     parse_override("formation_schedule[0].setpoints.r3.l_b=0.173")};
  EXPECT_NO_THROW(load_scenario_file(path, experiments::strategies(), loose));
  LoadOptions strict = loose;
  strict.overrides.push_back(parse_override("formation.followers[1].law.det_min=0.3"));
  try {
    load_scenario_file(path, experiments::strategies(), strict);
    ADD_FAILURE() << "accepted with det_min 0.3";
  } catch (const ScenarioError& e) {
    const ScenarioIssue& first = e.issues().front();
    EXPECT_EQ(first.key, "formation_schedule[0].setpoints.r3") << e.what();
    EXPECT_NE(first.reason.find("l_a = 0.173 m and l_b = 0.173 m"), std::string::npos) << first.reason;
    EXPECT_NE(first.reason.find("is not above 0.3"), std::string::npos) << first.reason;
  }
}

// k dt: the bound is on the product, so the same gain is fine at a smaller step.
TEST(BadInputs, GainBoundFollowsTheTimeStep) {
  const std::string path = (bad_dir() / "scn_gain_kdt_law.yaml").string();
  LoadOptions options;
  options.overrides.push_back(parse_override("simulation.dt=0.005"));  // 150 * 0.005 = 0.75
  EXPECT_NO_THROW(load_scenario_file(path, experiments::strategies(), options));
  // and the error names dt when --set made the step coarse.
  LoadOptions coarse;
  coarse.overrides.push_back(parse_override("simulation.dt=0.6"));  // Kanayama k1 = 2: 1.2 > 1
  try {
    load_scenario_file((bad_dir() / "scn_target_in_obstacle.yaml").string(), experiments::strategies(), coarse);
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    bool named = false;
    for (const ScenarioIssue& i : e.issues()) named = named || (i.key == "leader.tracking.k1" && i.kind == ErrorKind::out_of_range);
    EXPECT_TRUE(named) << e.what();
  }
}

}  // namespace
}  // namespace lcform
