#include "lcform/core/run_summary.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace lcform {

MetricsObserver::MetricsObserver(const Simulator& simulator)
    : settling_time_(simulator.scenario().simulation.settling_time),
      robots_(simulator.scenario().robots.size()),
      last_pose_(simulator.scenario().robots.size()),
      constraint_acc_(simulator.constraint_labels().size()),
      final_error_(simulator.constraint_labels().size()),
      setpoint_(simulator.constraint_labels().size(), 0.0),
      constraint_ended_(simulator.constraint_labels().size()),
      constraint_started_(simulator.constraint_labels().size()),
      fault_steps_(simulator.scenario().robots.size(), 0),
      string_stability_(simulator) {
  position_.resize(simulator.num_teams());
  heading_.resize(simulator.num_teams());
  final_tracking_.resize(simulator.num_teams());
  // Room for every fallback event, so that the run does not allocate.
  fallback_l_.reserve(simulator.max_fallback_events());
  fallback_psi_.reserve(simulator.max_fallback_events());
}

void MetricsObserver::on_step(const Simulator& simulator, const StepFrame& frame) {
  const std::size_t n = frame.robots.size();
  for (std::size_t i = 0; i < n; ++i) {
    const RobotFrame& rf = frame.robots[i];
    RobotMetrics& m = robots_[i];
    if (!first_) m.path_length += std::hypot(rf.pose.x - last_pose_[i].x, rf.pose.y - last_pose_[i].y);
    last_pose_[i] = rf.pose;
    if (rf.limit_flags != kLimitNone) ++m.limited_steps;
    if (rf.singular) ++m.singular_steps;
    if (rf.fault_flags != 0) ++fault_steps_[i];
    if (rf.filter_flags & kFilterActed) ++m.filter_steps;
    if (rf.filter_flags & kFilterInfeasible) ++m.filter_infeasible_steps;
    m.min_filter_margin = std::min(m.min_filter_margin, rf.filter_margin);
    // Safety: one source, the probe's samples (FCL for obstacles).
    const SafetySample& safety = rf.safety;
    if (safety.obstacle >= 0 && safety.obstacle_clearance < m.min_obstacle_clearance) {
      m.min_obstacle_clearance = safety.obstacle_clearance;
      m.min_obstacle = safety.obstacle;
      m.min_obstacle_time = frame.t;
    }
    if (safety.robot >= 0 && safety.robot_clearance < m.min_robot_clearance) {
      m.min_robot_clearance = safety.robot_clearance;
      m.min_robot = safety.robot;
      m.min_robot_time = frame.t;
    }
    if (safety.in_collision) {
      ++m.collision_steps;
      if (safety.swept_only) ++m.swept_collision_steps;
      if (!m.first_collision_time) m.first_collision_time = frame.t;
    }
    if (m.min_obstacle_clearance < safety_.min_obstacle_clearance) {
      safety_.min_obstacle_clearance = m.min_obstacle_clearance;
      safety_.min_obstacle_robot = static_cast<int>(i);
      safety_.min_obstacle = m.min_obstacle;
      safety_.min_obstacle_time = m.min_obstacle_time;
    }
    if (m.min_robot_clearance < safety_.min_robot_clearance) {
      safety_.min_robot_clearance = m.min_robot_clearance;
      safety_.min_robot_pair[0] = std::min(static_cast<int>(i), m.min_robot);
      safety_.min_robot_pair[1] = std::max(static_cast<int>(i), m.min_robot);
      safety_.min_robot_time = m.min_robot_time;
    }
  }
  bool any_collision = false, any_swept = false;
  for (std::size_t i = 0; i < n; ++i) {
    const SafetySample& safety = frame.robots[i].safety;
    if (safety.in_collision && !safety_.first_collision_time) {
      safety_.first_collision_time = frame.t;
      safety_.first_collision_robot = static_cast<int>(i);
    }
    any_collision = any_collision || safety.in_collision;
    any_swept = any_swept || (safety.in_collision && safety.swept_only);
  }
  if (any_collision) ++safety_.collision_steps;
  if (any_swept) ++safety_.swept_collision_steps;
  first_ = false;
  const bool settled = frame.t >= settling_time_;
  for (std::size_t k = 0; k < frame.leaders.size(); ++k) {
    const TrackingError& e = frame.leaders[k].error;
    final_tracking_[k] = e;
    if (settled) {
      position_[k].add(std::hypot(e.e1, e.e2));
      heading_[k].add(e.e3);
    }
  }
  const auto& labels = simulator.constraint_labels();
  for (std::size_t c = 0; c < labels.size(); ++c) {
    if (!simulator.constraint_active(c)) {
      // A formation schedule's change replaced its law (it ends now, if it was held), or has not brought it in yet.
      if (final_error_[c] && !constraint_ended_[c]) constraint_ended_[c] = frame.t;
      continue;
    }
    if (c >= simulator.start_constraints() && !constraint_started_[c]) constraint_started_[c] = frame.t;
    const ConstraintSample& s = frame.constraints[c];
    const double err = labels[c].kind == ConstraintKind::bearing ? wrap_angle(s.value - s.setpoint) : s.value - s.setpoint;
    final_error_[c] = err;
    setpoint_[c] = s.setpoint;
    // A follower that dropped out, fell back or took over the lead no longer keeps this constraint.
    if (frame.robots[static_cast<std::size_t>(labels[c].follower)].fault_flags & (kFaultDropped | kFaultFallback | kFaultLeading)) {
      if (!constraint_ended_[c]) constraint_ended_[c] = frame.t;
      continue;
    }
    if (settled) constraint_acc_[c].add(err);
  }
  string_stability_.add(frame);
  if (simulator.has_faults()) {
    const auto& events = simulator.fallback_events();
    while (fallback_l_.size() < events.size()) {
      fallback_l_.emplace_back();
      fallback_psi_.emplace_back();
    }
    for (std::size_t i = 0; i < n; ++i) {
      const int e = simulator.active_fallback(i);
      if (e < 0 || !settled || !(frame.robots[i].fault_flags & kFaultFallback)) continue;
      const FallbackEvent& ev = events[static_cast<std::size_t>(e)];
      const ConstraintSample* fs = simulator.fallback_samples(i);
      fallback_l_[static_cast<std::size_t>(e)].add(fs[0].value - ev.l);
      fallback_psi_[static_cast<std::size_t>(e)].add(wrap_angle(fs[1].value - ev.psi));
    }
  }
}

RunSummary MetricsObserver::summary(const Simulator& simulator) const {
  RunSummary s;
  s.status = simulator.status();
  s.end_time = simulator.time();
  s.steps = simulator.step_index();
  s.settling_time = settling_time_;
  s.time_to_target = simulator.time_to_target();
  s.end_without_collision = simulator.end_without_collision();
  const SetupResult* failed = nullptr;
  for (std::size_t k = 0; k < simulator.num_teams(); ++k) {
    s.planning_time += simulator.setup_result(k).planning_time;
    if (!simulator.setup_result(k).ok && failed == nullptr) failed = &simulator.setup_result(k);
  }
  if (failed != nullptr) {
    s.reason = failed->message;
  } else if (s.status == RunStatus::collision && safety_.first_collision_robot >= 0) {
    const Scenario& sc = simulator.scenario();
    const RobotMetrics& r = robots_[static_cast<std::size_t>(safety_.first_collision_robot)];
    char line[160];
    std::snprintf(line, sizeof line, "robot '%s' first collided at t = %.3f s%s",
                  sc.robots[static_cast<std::size_t>(safety_.first_collision_robot)].name.c_str(),
                  *safety_.first_collision_time, r.swept_collision_steps > 0 ? " (continuous check)" : "");
    s.reason = line;
    if (s.end_without_collision != RunStatus::running)
      s.reason += "; without it the run would have ended as " + std::string(to_string(s.end_without_collision));
  } else if (s.status == RunStatus::invalid && simulator.divergence().robot >= 0) {
    s.reason = format_divergence(simulator.divergence(), simulator.scenario(), simulator.envelope());
  } else {
    s.reason = simulator.end_reason();
  }
  s.safety = safety_;
  s.wall_time = 0.0;
  s.mean_step_time = simulator.timing().mean();
  s.max_step_time = simulator.timing().max;
  s.safety.measured = simulator.safety_probe() != nullptr;
  s.robots = robots_;
  for (const RobotMetrics& r : robots_) {
    s.singular_steps += r.singular_steps;
    s.limited_steps += r.limited_steps;
    s.filter_steps += r.filter_steps;
    s.filter_infeasible_steps += r.filter_infeasible_steps;
  }
  const Scenario& scenario = simulator.scenario();
  for (std::size_t k = 0; k < simulator.num_teams(); ++k) {
    TeamSummary t;
    t.name = scenario.teams[k].name;
    t.status = simulator.team_status(k);
    t.end_without_collision = simulator.team_end_without_collision(k);
    t.time_to_target = simulator.team_time_to_target(k);
    t.first_collision_time = simulator.team_collision_time(k);
    if (!simulator.setup_result(k).ok) t.reason = simulator.setup_result(k).message;
    else t.reason = simulator.team_end_reason(k);
    t.leader_path_length = robots_[static_cast<std::size_t>(scenario.teams[k].leader())].path_length;
    t.tracking.rms_position_error = position_[k].rms();
    t.tracking.max_position_error = position_[k].max();
    t.tracking.rms_heading_error = heading_[k].rms();
    t.tracking.final_error = final_tracking_[k];
    t.tracking.settled_samples = position_[k].count;
    s.teams.push_back(t);
  }
  s.tracking = s.teams.front().tracking;
  const auto& labels = simulator.constraint_labels();
  for (std::size_t c = 0; c < labels.size(); ++c) {
    // A constraint of a change that never fired was never held: not a figure of the run.
    if (c >= simulator.start_constraints() && !constraint_started_[c]) continue;
    ConstraintMetrics m;
    m.label = labels[c];
    m.setpoint = setpoint_[c];
    m.rms_error = constraint_acc_[c].rms();
    m.max_error = constraint_acc_[c].max();
    m.final_error = final_error_[c];
    m.ended = constraint_ended_[c];
    m.started = constraint_started_[c];
    s.constraints.push_back(m);
  }
  if (simulator.has_faults()) {
    s.faults.active = true;
    s.faults.fault_steps = fault_steps_;
    s.faults.dropouts = simulator.dropout_events();
    s.faults.fallback_law = simulator.registry().dropout_fallback;
    const auto& events = simulator.fallback_events();
    for (std::size_t e = 0; e < events.size(); ++e) {
      FallbackMetrics f;
      f.event = events[e];
      if (e < fallback_l_.size()) {
        f.rms_l_error = fallback_l_[e].rms();
        f.max_l_error = fallback_l_[e].max();
        f.rms_psi_error = fallback_psi_[e].rms();
        f.max_psi_error = fallback_psi_[e].max();
      }
      s.faults.fallbacks.push_back(f);
    }
  } else {
    s.faults.fault_steps.assign(robots_.size(), 0);
  }
  s.string_stability = string_stability_.summary();
  return s;
}

namespace {

/// "%.3g" of scale * v, or "n/a" when the figure was not measured.
std::string figure(const std::optional<double>& v, double scale = 1.0) {
  if (!v) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", scale * *v);
  return text;
}

}  // namespace

std::string RunSummary::brief_report(const Scenario& scenario) const {
  std::ostringstream o;
  char line[256];
  o << "scenario " << scenario.name << ": " << to_string(status);
  if (time_to_target) {
    std::snprintf(line, sizeof line, " in %.2f s", *time_to_target);
    o << line;
  }
  if (!reason.empty()) o << " (" << reason << ")";
  o << "\n";
  if (teams.size() > 1) {
    for (const TeamSummary& t : teams) {
      std::snprintf(line, sizeof line, "  team %s: %s", t.name.c_str(), std::string(to_string(t.status)).c_str());
      o << line;
      if (t.time_to_target) {
        std::snprintf(line, sizeof line, " in %.2f s", *t.time_to_target);
        o << line;
      }
      std::snprintf(line, sizeof line, "; leader path %.3f m; tracking error after %.1f s: ", t.leader_path_length,
                    settling_time);
      o << line;
      if (t.tracking.rms_position_error)
        o << "RMS " << figure(t.tracking.rms_position_error) << " m, max " << figure(t.tracking.max_position_error)
          << " m\n";
      else
        o << "n/a (no sample after the settling time)\n";
    }
  } else if (!robots.empty()) {
    std::snprintf(line, sizeof line, "  leader path %.3f m; tracking error after %.1f s: ", robots[0].path_length,
                  settling_time);
    o << line;
    if (tracking.rms_position_error)
      o << "RMS " << figure(tracking.rms_position_error) << " m, max " << figure(tracking.max_position_error) << " m\n";
    else
      o << "n/a (no sample after the settling time)\n";
  }
  for (const ConstraintMetrics& c : constraints) {
    const std::string& f = scenario.robots[static_cast<std::size_t>(c.label.follower)].name;
    const std::string& l = scenario.robots[static_cast<std::size_t>(c.label.leader)].name;
    if (c.label.kind != ConstraintKind::bearing) {
      // l, or a consensus law's dx, dy (both [m]).
      std::snprintf(line, sizeof line, "set-point %.4f m: ", c.setpoint);
      o << "  " << (c.label.kind == ConstraintKind::distance ? "l" : to_string(c.label.kind)) << "(" << l << ","
        << f << ")" << (c.label.kind == ConstraintKind::distance ? "   " : "  ") << line << "RMS error " << figure(c.rms_error, 1e3) << " mm, max "
        << figure(c.max_error, 1e3) << " mm\n";
    } else {
      // Set-points are printed in [0, 360) as scenario files give them (psi12 = 260, not -100).
      double setpoint_deg = rad_to_deg(c.setpoint);
      if (setpoint_deg < 0.0) setpoint_deg += 360.0;
      std::snprintf(line, sizeof line, "set-point %.2f deg: ", setpoint_deg);
      o << "  psi(" << l << "," << f << ") " << line << "RMS error " << figure(c.rms_error, rad_to_deg(1.0))
        << " deg, max " << figure(c.max_error, rad_to_deg(1.0)) << " deg\n";
    }
  }
  double min_obstacle = std::numeric_limits<double>::infinity();
  double min_robot = std::numeric_limits<double>::infinity();
  for (const RobotMetrics& r : robots) {
    min_obstacle = std::min(min_obstacle, r.min_obstacle_clearance);
    min_robot = std::min(min_robot, r.min_robot_clearance);
  }
  if (std::isfinite(min_obstacle) || std::isfinite(min_robot)) {
    // "none" where there is nothing to clear (no obstacle, or a single robot).
    auto clearance = [](double c) {
      char text[32];
      if (std::isfinite(c)) std::snprintf(text, sizeof text, "%.3f m", c);
      else std::snprintf(text, sizeof text, "none");
      return std::string(text);
    };
    o << "  min clearance: robot-obstacle " << clearance(min_obstacle) << ", robot-robot " << clearance(min_robot) << "\n";
  }
  if (safety.collision_steps > 0) {
    std::snprintf(line, sizeof line, "  collision: %lld steps, first at %.3f s (%lld seen only by the continuous check)\n",
                  static_cast<long long>(safety.collision_steps), safety.first_collision_time.value_or(0.0),
                  static_cast<long long>(safety.swept_collision_steps));
    o << line;
  }
  if (filter_steps > 0) {
    std::snprintf(line, sizeof line, "  safety filters acted in %lld robot-steps (%lld infeasible: fallback)\n",
                  static_cast<long long>(filter_steps), static_cast<long long>(filter_infeasible_steps));
    o << line;
  }
  for (const DropoutEvent& d : faults.dropouts) {
    std::snprintf(line, sizeof line, "  dropout: '%s' %s at t = %.3f s\n",
                  scenario.robots[static_cast<std::size_t>(d.robot)].name.c_str(),
                  d.mode == Availability::left ? "left" : "stopped", d.time);
    o << line;
  }
  for (const FallbackMetrics& f : faults.fallbacks) {
    std::snprintf(line, sizeof line,
                  "  fallback: '%s' lost '%s' at t = %.3f s, keeps (l %.4f m, psi %.2f deg) to '%s': max error ",
                  scenario.robots[static_cast<std::size_t>(f.event.follower)].name.c_str(),
                  scenario.robots[static_cast<std::size_t>(f.event.lost)].name.c_str(), f.event.time, f.event.l,
                  rad_to_deg(f.event.psi), scenario.robots[static_cast<std::size_t>(f.event.leader)].name.c_str());
    o << line << figure(f.max_l_error, 1e3) << " mm, " << figure(f.max_psi_error, rad_to_deg(1.0)) << " deg\n";
  }
  for (const StringStabilityTeam& t : string_stability) {
    if (!t.chain_like || t.robots.size() < 2) continue;
    auto ratio = [&](const RatioSummary& r) {
      std::string text = "max " + figure(r.max);
      if (r.max) text += " (" + scenario.robots[static_cast<std::size_t>(r.max_robot)].name + ")";
      return text + ", geometric mean " + figure(r.geometric_mean);
    };
    o << "  string stability";
    if (teams.size() > 1) o << " of team " << teams[static_cast<std::size_t>(t.team)].name;
    std::snprintf(line, sizeof line, " (%s of %zu robots, from %.1f s): ", t.branched ? "tree" : "chain",
                  t.robots.size(), t.from);
    o << line << "yaw-rate ratio " << ratio(t.yaw_rate_ratio) << "; error ratio " << ratio(t.error_ratio) << "\n";
  }
  std::snprintf(line, sizeof line,
                "  singular steps %lld, limited steps %lld; %lld steps in %.3f s wall (step %.2f us mean, %.2f us max)\n",
                static_cast<long long>(singular_steps), static_cast<long long>(limited_steps),
                static_cast<long long>(steps), wall_time, 1e6 * mean_step_time, 1e6 * max_step_time);
  o << line;
  return o.str();
}

}  // namespace lcform
