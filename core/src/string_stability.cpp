// String stability along chain-like formation graphs (string_stability.hpp;
// docs/equations.md section 18).
#include "lcform/core/string_stability.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace lcform {

namespace {

std::string quoted(const Scenario& sc, int robot) { return "'" + sc.robots[static_cast<std::size_t>(robot)].name + "'"; }

}  // namespace

ChainStructure chain_structure(const Scenario& scenario, std::size_t team) {
  const TeamConfig& tc = scenario.teams[team];
  ChainStructure s;
  const int n = tc.num_robots;
  s.robots.resize(static_cast<std::size_t>(n));
  s.predecessor.assign(static_cast<std::size_t>(n), -1);
  s.depth.assign(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) s.robots[static_cast<std::size_t>(i)] = tc.first_robot + i;
  // Every follower keeps its formation to exactly one robot.
  std::vector<char> has_entry(static_cast<std::size_t>(n), 0);
  for (const FollowerConfig& f : tc.followers) {
    const int local = f.robot - tc.first_robot;
    if (local <= 0 || local >= n) continue;  // the loader keeps followers in their team, after the leader
    if (f.leaders.size() != 1) {
      std::string names;
      for (std::size_t k = 0; k < f.leaders.size(); ++k) names += (k > 0 ? ", " : "") + quoted(scenario, f.leaders[k]);
      s.reason = quoted(scenario, f.robot) + " keeps its formation to " + std::to_string(f.leaders.size()) +
                 " robots (" + names + "), not to one predecessor";
      return s;
    }
    s.predecessor[static_cast<std::size_t>(local)] = f.leaders.front();
    has_entry[static_cast<std::size_t>(local)] = 1;
  }
  for (int i = 1; i < n; ++i)
    if (!has_entry[static_cast<std::size_t>(i)]) {
      s.reason = quoted(scenario, tc.first_robot + i) + " has no formation law";
      return s;
    }
  // Following predecessors from every follower reaches the leader (no cycle
  // among laws that may name later robots). Depths are filled as found; a
  // walk longer than the team has robots is a cycle.
  std::vector<char> known(static_cast<std::size_t>(n), 0);
  known[0] = 1;
  for (int i = 1; i < n; ++i) {
    int walk = i, steps = 0;
    while (!known[static_cast<std::size_t>(walk)] && steps <= n) {
      walk = s.predecessor[static_cast<std::size_t>(walk)] - tc.first_robot;
      ++steps;
      if (walk < 0 || walk >= n) break;
    }
    if (walk < 0 || walk >= n || !known[static_cast<std::size_t>(walk)]) {
      s.reason = quoted(scenario, tc.first_robot + i) + " does not lead back to the team's leader " +
                 quoted(scenario, tc.first_robot) + " through single predecessors (a cycle)";
      return s;
    }
    // Second pass along the same walk: depths from the known end.
    int depth = s.depth[static_cast<std::size_t>(walk)] + steps;
    for (int w = i; !known[static_cast<std::size_t>(w)];
         w = s.predecessor[static_cast<std::size_t>(w)] - tc.first_robot) {
      s.depth[static_cast<std::size_t>(w)] = depth--;
      known[static_cast<std::size_t>(w)] = 1;
    }
  }
  std::vector<int> successors(static_cast<std::size_t>(n), 0);
  for (int i = 1; i < n; ++i)
    if (++successors[static_cast<std::size_t>(s.predecessor[static_cast<std::size_t>(i)] - tc.first_robot)] > 1)
      s.branched = true;
  s.chain_like = true;
  return s;
}

RatioSummary summarise_ratios(const std::vector<std::optional<double>>& ratios, const std::vector<int>& robots) {
  RatioSummary r;
  double sum_log = 0.0;
  for (std::size_t i = 0; i < ratios.size(); ++i) {
    if (!ratios[i]) continue;
    if (!r.max || *ratios[i] > *r.max) {
      r.max = *ratios[i];
      r.max_robot = robots[i];
    }
    ++r.links;
    // A zero ratio (a follower whose peak is exactly 0) would make the mean 0 whatever the other links do.
    if (!(*ratios[i] > 0.0)) continue;
    sum_log += std::log(*ratios[i]);
    ++r.geometric_mean_links;
  }
  if (r.geometric_mean_links > 0) r.geometric_mean = std::exp(sum_log / r.geometric_mean_links);
  return r;
}

StringStabilityAccumulator::StringStabilityAccumulator(const Simulator& simulator)
    : from_(simulator.scenario().simulation.string_stability_start()), simulator_(&simulator) {
  const Scenario& sc = simulator.scenario();
  slot_of_robot_.assign(sc.robots.size(), -1);
  for (std::size_t k = 0; k < sc.teams.size(); ++k) {
    structure_.push_back(chain_structure(sc, k));
    const ChainStructure& s = structure_.back();
    if (!s.chain_like) continue;
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      slot_of_robot_[static_cast<std::size_t>(s.robots[i])] = static_cast<int>(robot_of_slot_.size());
      robot_of_slot_.push_back(s.robots[i]);
      team_of_slot_.push_back(static_cast<int>(k));
      leads_team_.push_back(i == 0 ? 1 : 0);
    }
  }
  const auto& labels = simulator.constraint_labels();
  constraints_.resize(labels.size());
  // The distance label of each (follower, leader) pair, for the bearings' arcs
  // (docs/equations.md section 10); one pass, whatever the number of robots.
  std::unordered_map<std::uint64_t, int> distance_label;
  const auto pair_key = [&](const ConstraintLabel& l) {
    return static_cast<std::uint64_t>(l.follower) * sc.robots.size() + static_cast<std::uint64_t>(l.leader);
  };
  for (std::size_t c = 0; c < labels.size(); ++c)
    if (labels[c].kind == ConstraintKind::distance) distance_label[pair_key(labels[c])] = static_cast<int>(c);
  for (std::size_t c = 0; c < labels.size(); ++c) {
    ConstraintUse& u = constraints_[c];
    // The start graph's constraints only (a schedule's new laws come after them).
    if (c >= simulator.start_constraints()) continue;
    u.slot = slot_of_robot_[static_cast<std::size_t>(labels[c].follower)];
    u.bearing = labels[c].kind == ConstraintKind::bearing;
    if (!u.bearing || u.slot < 0) continue;
    const auto found = distance_label.find(pair_key(labels[c]));
    if (found != distance_label.end()) u.scale_label = found->second;
  }
  const std::size_t slots = robot_of_slot_.size();
  error_.resize(slots);
  yaw_rate_.resize(slots);
  ended_.resize(slots);
  sum_sq_.assign(slots, 0.0);
  rewired_.assign(slots, 0);
}

void StringStabilityAccumulator::add(const StepFrame& frame) {
  if (robot_of_slot_.empty()) return;
  const bool in_window = frame.t >= from_;
  for (std::size_t c = 0; c < constraints_.size(); ++c) {
    const ConstraintUse& u = constraints_[c];
    if (u.slot < 0) continue;
    if (!simulator_->constraint_active(c)) {
      rewired_[static_cast<std::size_t>(u.slot)] = 1;
      continue;
    }
    const ConstraintSample& s = frame.constraints[c];
    double e = s.value - s.setpoint;
    if (u.bearing) e = wrap_angle(e) * (u.scale_label >= 0 ? frame.constraints[static_cast<std::size_t>(u.scale_label)].setpoint : 1.0);
    sum_sq_[static_cast<std::size_t>(u.slot)] += e * e;
  }
  for (std::size_t slot = 0; slot < robot_of_slot_.size(); ++slot) {
    const double sum_sq = sum_sq_[slot];
    sum_sq_[slot] = 0.0;
    if (ended_[slot]) continue;
    if (rewired_[slot]) {
      ended_[slot] = frame.t;
      continue;
    }
    const RobotFrame& rf = frame.robots[static_cast<std::size_t>(robot_of_slot_[slot])];
    const unsigned left_its_place = leads_team_[slot] ? kFaultDropped : (kFaultDropped | kFaultFallback | kFaultLeading);
    if (rf.fault_flags & left_its_place) {
      ended_[slot] = frame.t;
      continue;
    }
    if (!in_window) continue;
    double error = std::sqrt(sum_sq);
    if (leads_team_[slot]) {
      const TrackingError& te = frame.leaders[static_cast<std::size_t>(team_of_slot_[slot])].error;
      error = std::hypot(te.e1, te.e2);
    }
    error_[slot].add(error, frame.t);
    yaw_rate_[slot].add(std::abs(rf.applied.omega), frame.t);
  }
}

std::vector<StringStabilityTeam> StringStabilityAccumulator::summary() const {
  std::vector<StringStabilityTeam> out;
  std::size_t slot = 0;
  for (std::size_t k = 0; k < structure_.size(); ++k) {
    const ChainStructure& s = structure_[k];
    StringStabilityTeam t;
    t.team = static_cast<int>(k);
    t.chain_like = s.chain_like;
    t.branched = s.branched;
    t.reason = s.reason;
    t.from = from_;
    if (s.chain_like) {
      const std::size_t first = slot;
      std::vector<std::optional<double>> error_ratios, yaw_ratios;
      std::vector<int> followers;
      for (std::size_t i = 0; i < s.robots.size(); ++i, ++slot) {
        StringStabilityRobot r;
        r.robot = s.robots[i];
        r.predecessor = s.predecessor[i];
        r.depth = s.depth[i];
        if (error_[slot].measured) {
          r.peak_error = error_[slot].value;
          r.peak_error_time = error_[slot].time;
        }
        if (yaw_rate_[slot].measured) {
          r.peak_yaw_rate = yaw_rate_[slot].value;
          r.peak_yaw_rate_time = yaw_rate_[slot].time;
        }
        r.ended = ended_[slot];
        if (r.predecessor >= 0) {
          const std::size_t p = first + static_cast<std::size_t>(r.predecessor - s.robots.front());
          auto ratio = [](const Peak& follower, const Peak& predecessor) -> std::optional<double> {
            if (!follower.measured || !predecessor.measured || !(predecessor.value > 0.0)) return std::nullopt;
            return follower.value / predecessor.value;
          };
          r.error_ratio = ratio(error_[slot], error_[p]);
          r.yaw_rate_ratio = ratio(yaw_rate_[slot], yaw_rate_[p]);
          error_ratios.push_back(r.error_ratio);
          yaw_ratios.push_back(r.yaw_rate_ratio);
          followers.push_back(r.robot);
        }
        t.robots.push_back(r);
      }
      t.error_ratio = summarise_ratios(error_ratios, followers);
      t.yaw_rate_ratio = summarise_ratios(yaw_ratios, followers);
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace lcform
