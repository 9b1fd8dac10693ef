// String stability as a measured figure (README "String stability of
// chains", docs/equations.md section 18): for every team whose formation
// graph is chain-like, the peak formation error and the peak yaw rate of
// each robot along the graph, and the ratio of each follower's peak to its
// predecessor's.
//
// Chain-like: every follower keeps its formation to exactly one robot (its
// law's `leaders:` list has one entry, whatever the law), its predecessor,
// and following predecessors from any follower reaches the team's leader.
// That makes the graph a tree rooted at the leader; it is a `chain` when no
// robot is the predecessor of two followers, else a `tree`. Anything else
// (the seed's l-l follower with two leaders, a consensus follower with two
// neighbours, two consensus followers that keep to each other) is not
// chain-like, and the team's entry says why and holds no figures.
//
// What is measured, over the frames at or after
// SimulationConfig::string_stability_start() (by default the settling
// time, so that the errors of a perturbed start do not count):
// - a follower's formation error: the root sum of squares of its
//   constraints' errors at a frame, a bearing error (wrapped) counted as the
//   arc at the distance set-point to the same robot at that frame (1 m if it
//   has none), as the tuner's formation cost counts it (docs/equations.md
//   section 10): for l-psi sqrt(e_l^2 + (l_d e_psi)^2), for a consensus
//   follower with one neighbour sqrt(e_dx^2 + e_dy^2) [m];
// - the team leader's error: its tracking position error sqrt(e1^2 + e2^2) [m];
// - the yaw rate: |omega| of the applied command (trajectory.csv's omega) [rad/s].
// A robot's figures stop at the first frame at which it no longer keeps its
// place in the graph (it dropped out, fell back to another leader, or took
// over the lead), as the per-constraint errors do. A ratio is absent when
// either peak is absent (no frame in the window) or the predecessor's peak
// is 0. The accumulator is an observer's member: sized once, it allocates
// nothing per step.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lcform/core/simulator.hpp"

namespace lcform {

/// The graph of one team as string stability sees it.
struct ChainStructure {
  bool chain_like = false;
  bool branched = false;           // some robot is the predecessor of two followers: a tree, not a chain
  std::string reason;              // why the team is not chain-like (empty when it is)
  std::vector<int> robots;         // the team's robots in robot order (the leader first)
  std::vector<int> predecessor;    // per entry of `robots`: its predecessor's robot index (-1: the leader)
  std::vector<int> depth;          // per entry: links from the leader (0: the leader)
};

/// The structure of team `team` of the scenario (the graph as the file gives
/// it; a hand-over or fallback during the run ends the robots it rewires).
ChainStructure chain_structure(const Scenario& scenario, std::size_t team);

/// One robot's figures along a chain-like graph.
struct StringStabilityRobot {
  int robot = -1;
  int predecessor = -1;                        // -1: the team's leader
  int depth = 0;
  std::optional<double> peak_error;            // [m] formation error (leader: tracking position error)
  std::optional<double> peak_error_time;       // [s]
  std::optional<double> error_ratio;           // peak_error / the predecessor's
  std::optional<double> peak_yaw_rate;         // [rad/s] |omega| applied
  std::optional<double> peak_yaw_rate_time;    // [s]
  std::optional<double> yaw_rate_ratio;        // peak_yaw_rate / the predecessor's
  std::optional<double> ended;                 // [s] when it left its place in the graph
};

/// The largest and the geometric mean of one kind of ratio over a graph's links.
struct RatioSummary {
  std::optional<double> max;             // the largest ratio of any link
  int max_robot = -1;                    // the follower of that link
  int links = 0;                         // links with a ratio
  std::optional<double> geometric_mean;  // exp(mean(ln ratio)) over the links with a positive ratio
  int geometric_mean_links = 0;          // links with a positive ratio (a zero ratio is left out of the mean)
};

struct StringStabilityTeam {
  int team = 0;
  bool chain_like = false;
  bool branched = false;
  std::string reason;
  double from = 0.0;                         // [s] peaks are taken at frames t >= from
  std::vector<StringStabilityRobot> robots;  // chain-like only: the team's robots in robot order
  RatioSummary error_ratio;
  RatioSummary yaw_rate_ratio;
};

/// The largest and geometric-mean ratio of `ratios` (absent entries skipped);
/// `robots[i]` names the follower of ratios[i].
RatioSummary summarise_ratios(const std::vector<std::optional<double>>& ratios, const std::vector<int>& robots);

class StringStabilityAccumulator {
 public:
  explicit StringStabilityAccumulator(const Simulator& simulator);
  /// One frame (from an observer, outside the step): allocates nothing.
  void add(const StepFrame& frame);
  /// Every team's entry, in team order.
  std::vector<StringStabilityTeam> summary() const;

 private:
  struct Peak {
    double value = 0.0;
    double time = 0.0;
    bool measured = false;
    void add(double v, double t) {
      if (!std::isfinite(v)) return;  // only a diverged run's last frame can hold one
      if (!measured || v > value) {
        value = v;
        time = t;
      }
      measured = true;
    }
  };
  /// Per constraint label: which slot it adds to, and for a bearing the
  /// label whose set-point scales it (-1: scale 1 m).
  struct ConstraintUse {
    int slot = -1;
    int scale_label = -1;
    bool bearing = false;
  };
  double from_ = 0.0;
  std::vector<ChainStructure> structure_;    // per team
  std::vector<int> slot_of_robot_;           // per robot: its slot, -1 if its team is not chain-like
  std::vector<int> robot_of_slot_;
  std::vector<int> team_of_slot_;
  std::vector<char> leads_team_;             // per slot: the team's leader (tracking error)
  std::vector<ConstraintUse> constraints_;   // per constraint label
  std::vector<Peak> error_, yaw_rate_;       // per slot
  std::vector<std::optional<double>> ended_; // per slot
  std::vector<double> sum_sq_;               // per slot, scratch of one frame
  // A formation schedule's change that rewires a follower ends its slot (the
  // chain is the start graph's): its start constraints are no longer held.
  const Simulator* simulator_ = nullptr;
  std::vector<char> rewired_;                // per slot, scratch of one frame
};

}  // namespace lcform
