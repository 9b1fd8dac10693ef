// The simulator's formation schedules (simulator.hpp, formation_schedule.hpp;
// docs/equations.md section 17): which change fires at a step, and the
// transition that moves its set-points along the trapezoid in thirds. Runs in
// phase 1 after every leader's reference and before the followers' laws, on
// storage sized in make_schedule: no allocation, I/O or exceptions. Members
// of BasicSimulator<T>, instantiated here for double and Jet.
#include <algorithm>
#include <cmath>
#include <limits>

#include "lcform/core/fixed_buffer.hpp"
#include "lcform/core/simulator.hpp"

namespace lcform {

template <class T>
void BasicSimulator<T>::make_schedule() {
  std::size_t changes = 0;
  for (const TeamConfig& tc : scenario_.teams) changes += tc.schedule.size();
  if (changes == 0) return;
  // Every constraint's set-point at the start: the law's k-th set-point
  // (law_setpoints, FormationController_::set_setpoint); a change's new law's, its options' values.
  setpoint_.assign(labels_.size(), 0.0);
  for (std::size_t k = 0; k < followers_.size(); ++k) {
    const FollowerConfig& f = *followers_[k];
    const std::vector<LawSetpoint> points = law_setpoints(registry_.formations.find(f.law.type)->params, f.law.params);
    for (std::size_t c = 0; c < points.size() && static_cast<int>(c) < laws_[k]->num_constraints(); ++c)
      setpoint_[static_cast<std::size_t>(constraint_offset_[k]) + c] = points[c].value;
  }
  transition_from_ = setpoint_;
  // A new law's samples before its change: no measurement, its set-point (the
  // tuner's bearing scale reads it; observers skip inactive constraints).
  for (std::size_t c = start_constraints_; c < labels_.size(); ++c) frame_.constraints[c] = ConstraintSample_<T>{T(0.0), T(setpoint_[c])};
  change_events_.reserve(changes);
  schedule_.assign(teams_.size(), ScheduleState{});
  for (std::size_t k = 0; k < teams_.size(); ++k) schedule_[k].start_width = -1.0;  // measured at the first step
}

/// The team's width across its leader's reference heading [m]: the extent
/// of its active robots' centres along the normal, plus a footprint each side.
template <class T>
double BasicSimulator<T>::formation_width(std::size_t k) const {
  const TeamConfig& tc = scenario_.teams[k];
  const Reference& ref = frame_.leaders[k].reference;
  const double nx = -std::sin(ref.pose.theta), ny = std::cos(ref.pose.theta);
  const Pose_<T>& lp = poses_[static_cast<std::size_t>(teams_[k].leader)];
  double lo = 0.0, hi = 0.0, radius = 0.0;
  for (int i = tc.first_robot; i < tc.first_robot + tc.num_robots; ++i) {
    const auto r = static_cast<std::size_t>(i);
    if (dropped(r)) continue;
    const double s = (value_of(poses_[r].x) - value_of(lp.x)) * nx + (value_of(poses_[r].y) - value_of(lp.y)) * ny;
    lo = std::min(lo, s);
    hi = std::max(hi, s);
    radius = std::max(radius, scenario_.robots[r].radius);
  }
  return hi - lo + 2.0 * radius;
}

template <class T>
bool BasicSimulator<T>::change_fires(std::size_t k, const FormationChange& c, double t) {
  const ScheduleState& st = schedule_[k];
  const Reference& ref = frame_.leaders[k].reference;
  switch (c.trigger) {
    case ScheduleTrigger::time:
      return t >= c.at - 1e-9;  // the first step at or after `at` (t = k dt in floating point)
    case ScheduleTrigger::dropout:
      return dropped(static_cast<std::size_t>(c.robot));
    case ScheduleTrigger::cycle_enter:
      // The reference starts going round an obstacle, or turns to another one.
      return ref.mode == ReferenceMode::avoiding &&
             (st.last_mode != ReferenceMode::avoiding || st.last_obstacle != ref.obstacle);
    case ScheduleTrigger::cycle_leave:
      return st.last_mode == ReferenceMode::avoiding && ref.mode != ReferenceMode::avoiding;
    case ScheduleTrigger::narrow:
    case ScheduleTrigger::clear: {
      // Sample the straight line along the reference's heading: narrow from the
      // reference to the look-ahead; clear from the formation's rear (its
      // robot farthest behind, less a footprint) to the look-ahead, so that the
      // formation opens only once all of it is out.
      const bool narrow = c.trigger == ScheduleTrigger::narrow;
      const double need = (c.width ? *c.width : narrow ? formation_width(k) : st.start_width) + c.margin;
      const double cx = std::cos(ref.pose.theta), cy = std::sin(ref.pose.theta);
      double rear = 0.0;
      if (!narrow) {
        const TeamConfig& tc = scenario_.teams[k];
        for (int i = tc.first_robot; i < tc.first_robot + tc.num_robots; ++i) {
          const auto r = static_cast<std::size_t>(i);
          if (dropped(r)) continue;
          const double along = (value_of(poses_[r].x) - ref.pose.x) * cx + (value_of(poses_[r].y) - ref.pose.y) * cy;
          rear = std::min(rear, along - scenario_.robots[r].radius);
        }
      }
      const int samples = narrow ? 9 : 17;
      for (int j = 0; j < samples; ++j) {
        const double s = rear + (c.look_ahead - rear) * static_cast<double>(j) / static_cast<double>(samples - 1);
        const double w = free_width_across(teams_[k].world, Vec2{ref.pose.x + s * cx, ref.pose.y + s * cy}, ref.pose.theta, need);
        if (narrow && w < need) return true;
        if (!narrow && w < need) {
          schedule_[k].blocked = true;
          return false;
        }
      }
      // Clear: the span is free again after it was not (a formation that
      // never met a narrow place does not "open again").
      return !narrow && st.blocked;
    }
  }
  return false;
}

template <class T>
void BasicSimulator<T>::update_schedule(std::size_t k, double t) {
  ScheduleState& st = schedule_[k];
  const std::vector<FormationChange>& schedule = scenario_.teams[k].schedule;
  if (st.start_width < 0.0) st.start_width = formation_width(k);
  if (!st.moving && st.next < schedule.size() && change_fires(k, schedule[st.next], t)) {
    // Fire: every changed set-point starts where it is now; the slowest at its bounds sets the duration.
    const FormationChange& c = schedule[st.next];
    change_graph(k, st.next, t);  // a new graph: its laws take over, their set-points where they measure
    double duration = 0.0;
    for (const SetpointChange& s : c.setpoints) {
      const auto label = static_cast<std::size_t>(constraint_offset_[static_cast<std::size_t>(law_of_robot_[static_cast<std::size_t>(s.follower)])] + s.constraint);
      transition_from_[label] = setpoint_[label];
      duration = std::max(duration, s.bearing ? transition_time(bearing_step(setpoint_[label], s.value), c.limits.psi_rate_max(),
                                                                c.limits.psi_accel_max())
                                              : transition_time(s.value - setpoint_[label], c.limits.l_rate_max, c.limits.l_accel_max));
    }
    st.moving = true;
    st.t0 = t;
    st.duration = duration;
    if (has_reserved_room(change_events_))  // always: reserved for every change (make_schedule), each fires once
      change_events_.push_back(FormationChangeEvent{static_cast<int>(k), static_cast<int>(st.next), t, duration});
  }
  if (st.moving) {
    const FormationChange& c = schedule[st.next];
    const bool done = !(st.duration > 0.0) || t - st.t0 >= st.duration;
    const double s = done ? 1.0 : transition_fraction((t - st.t0) / st.duration);
    for (const SetpointChange& sc : c.setpoints) {
      const auto law = static_cast<std::size_t>(law_of_robot_[static_cast<std::size_t>(sc.follower)]);
      const auto label = static_cast<std::size_t>(constraint_offset_[law] + sc.constraint);
      const double from = transition_from_[label];
      const double value = done ? sc.value
                                : sc.bearing ? wrap_angle(from + s * bearing_step(from, sc.value)) : from + s * (sc.value - from);
      setpoint_[label] = value;
      laws_[law]->set_setpoint(sc.constraint, value);
    }
    if (done) {
      st.moving = false;
      st.blocked = false;  // the next change is watched from now on
      ++st.next;
    }
  }
  st.last_mode = frame_.leaders[k].reference.mode;
  st.last_obstacle = frame_.leaders[k].reference.obstacle;
}

/// A change's new graph, when it fires at t: each follower it lists leaves
/// its law (whose constraints end now) for the new one, prepared at set-up,
/// whose set-points start at what it measures now to its new leaders (as it
/// sees them: its error is zero at t, so its feedback does not jump); the
/// transition then moves them to the law's own values. A follower on a
/// dropout fallback leaves it for its new law, and falls back again at once
/// if a new leader of it has dropped out.
template <class T>
void BasicSimulator<T>::change_graph(std::size_t k, std::size_t change, double t) {
  const int first = change_laws_[k][change];
  if (first < 0) return;
  const FormationChange& c = scenario_.teams[k].schedule[change];
  for (std::size_t e = 0; e < c.followers.size(); ++e) {
    const std::size_t a = static_cast<std::size_t>(first) + e;
    const FollowerConfig& f = *followers_[a];
    const auto j = static_cast<std::size_t>(f.robot);
    const auto old = static_cast<std::size_t>(law_of_robot_[j]);
    int from = followers_[old]->leaders.front();
    if (active_fallback_[j] >= 0) from = fallback_events_[static_cast<std::size_t>(active_fallback_[j])].leader;
    // The old law's constraints end: no longer measured, their samples zero.
    for (int q = 0; q < laws_[old]->num_constraints(); ++q) {
      const auto slot = static_cast<std::size_t>(constraint_offset_[old] + q);
      constraint_active_[slot] = 0;
      frame_.constraints[slot] = ConstraintSample_<T>{};
    }
    // What the new law measures now: its own samples, from its leaders' poses
    // (the samples need no command; its command of this step comes later, in robot order).
    // A law that reads its team leader (a consensus law's leader frame) is
    // given its pose as sensed, as in the step (the samples read no command:
    // none is heard here, so no communication fault is drawn twice).
    for (std::size_t s = 0; s < f.leaders.size(); ++s) {
      LCFORM_ASSERT_FITS(s, leader_buffer_);
      leader_buffer_[s] = LeaderState_<T>{seen_pose(static_cast<std::size_t>(f.leaders[s])), Twist_<T>{}};
    }
    std::size_t given = f.leaders.size();
    if (law_specs_[a].reads_team_leader) {
      LCFORM_ASSERT_FITS(given, leader_buffer_);
      leader_buffer_[given++] = LeaderState_<T>{seen_pose(static_cast<std::size_t>(teams_[k].leader)), Twist_<T>{}};
    }
    const int nc = laws_[a]->num_constraints();
    assert(constraint_offset_[a] + nc <= static_cast<int>(frame_.constraints.size()));
    const std::span<ConstraintSample_<T>> samples(frame_.constraints.data() + constraint_offset_[a], static_cast<std::size_t>(nc));
    laws_[a]->command(seen_pose(j), std::span<const LeaderState_<T>>(leader_buffer_.data(), given), samples);
    for (int q = 0; q < nc; ++q) {
      const auto slot = static_cast<std::size_t>(constraint_offset_[a] + q);
      const double measured = value_of(samples[static_cast<std::size_t>(q)].value);
      setpoint_[slot] = transition_from_[slot] = measured;
      laws_[a]->set_setpoint(q, measured);
      constraint_active_[slot] = 1;
    }
    active_law_[static_cast<std::size_t>(follower_of_robot_[j])] = a;
    law_of_robot_[j] = static_cast<int>(a);
    active_fallback_[j] = -1;  // its new law replaces a fallback
    if (has_reserved_room(graph_events_))  // always: reserved for every entry of every change (the constructor)
      graph_events_.push_back(GraphChangeEvent{static_cast<int>(k), static_cast<int>(change), f.robot, from, f.leaders.front(), t});
  }
  if (!faults_.empty()) update_fallbacks(t);  // a new leader that has dropped out
}

#define LCFORM_INSTANTIATE(T)                                                                        \
  template void BasicSimulator<T>::make_schedule();                                                  \
  template double BasicSimulator<T>::formation_width(std::size_t) const;                             \
  template bool BasicSimulator<T>::change_fires(std::size_t, const FormationChange&, double);       \
  template void BasicSimulator<T>::update_schedule(std::size_t, double);                             \
  template void BasicSimulator<T>::change_graph(std::size_t, std::size_t, double);
LCFORM_INSTANTIATE(double)
LCFORM_INSTANTIATE(Jet)
#undef LCFORM_INSTANTIATE

}  // namespace lcform
