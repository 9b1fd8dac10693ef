// Formation schedules (formation_schedule.hpp, docs/equations.md section 17):
// the trapezoid in thirds keeps every set-point's rate and acceleration within
// its bounds; a run's set-points (formation.csv's rows) move along it from
// where they were to their new values without a jump; after the transition
// the error decays as the law's closed loop says, e(t_end) exp(-k (t - t_end)),
// with a deviation that halves with dt; every trigger fires at its step; the
// resolved file reloads to the same run bit for bit; validation refuses
// transitions the followers' drive limits cannot follow. A change that gives
// a new graph (followers or a preset) starts each new law with no error, its
// set-points then follow the trapezoid from what it measured, its error
// decays at the law's rate after it; formation.csv's rows, summary.json's
// rewirings and the tuner follow the new constraints.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <map>
#include <set>
#include <vector>

#include <unistd.h>

#include "lcform/testing/plugin_checks.hpp"
#include "lcform/core/formation_schedule.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/tuning/tuning_problem.hpp"
#include "lcform/tuning/tuning_spec.hpp"

#include <nlohmann/json.hpp>

namespace lcform {
namespace {

/// A leader on a straight line at 0.2 m/s and one l-psi follower (l = 0.2 m,
/// psi = 180 deg, k_l = 2, k_psi = 1.5), exact arcs, no target; `schedule` is
/// the formation_schedule list.
std::string two_robots(const std::string& schedule, double dt = 0.01, const std::string& limits = "{}",
                       double duration = 8.0) {
  std::ostringstream s;
  s << "name: schedule\nsimulation: {dt: " << dt << ", duration: " << duration
    << ", integrator: exact}\nworld: {target: null}\n"
       "robot_defaults: {limits: "
    << limits
    << "}\nrobots:\n  - {name: r1, pose: [0, 0, 0]}\n  - {name: r2, pose: setpoints}\n"
       "leader:\n  reference: {type: line, speed: 0.2}\n  tracking: {type: kanayama}\n"
       "formation:\n  followers:\n"
       "    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 180, k_l: 2, k_psi: 1.5}}\n"
       "formation_schedule:\n"
    << schedule << "\n";
  return s.str();
}

const char* kChange =
    "  - {at: 1.0, l_rate_max: 0.1, l_accel_max: 0.2, psi_rate_max_deg: 30, psi_accel_max_deg: 60,\n"
    "     setpoints: {r2: {l: 0.35, psi_deg: 150}}}";

experiments::RunResult run_text(const std::string& text) {
  const Scenario sc = load_scenario_text(text, "schedule.yaml", experiments::strategies());
  return experiments::simulate(sc, experiments::strategies());
}

/// Per constraint (0: l, 1: psi): every recorded step's sample, in step order.
std::vector<std::vector<ConstraintSample>> samples(const experiments::RunResult& run) {
  std::vector<std::vector<ConstraintSample>> out(run.simulator->constraint_labels().size());
  for (const ConstraintRow& row : run.recorder->constraints()) out[static_cast<std::size_t>(row.constraint)].push_back(row.sample);
  return out;
}

TEST(FormationSchedule, TrapezoidInThirdsKeepsItsBounds) {
  EXPECT_EQ(transition_fraction(0.0), 0.0);
  EXPECT_EQ(transition_fraction(1.0), 1.0);
  EXPECT_DOUBLE_EQ(transition_fraction(0.5), 0.5);
  const int n = 3000;
  double peak_rate = 0.0, peak_accel = 0.0;
  for (int i = 1; i < n; ++i) {
    const double h = 1.0 / n, tau = i * h;
    const double rate = (transition_fraction(tau + h) - transition_fraction(tau - h)) / (2 * h);
    const double accel = (transition_fraction(tau + h) - 2 * transition_fraction(tau) + transition_fraction(tau - h)) / (h * h);
    peak_rate = std::max(peak_rate, rate);
    peak_accel = std::max(peak_accel, std::abs(accel));
  }
  EXPECT_NEAR(peak_rate, kTransitionPeakRate, 1e-6);
  EXPECT_LE(peak_accel, kTransitionPeakAccel + 1e-6);
  EXPECT_GT(peak_accel, kTransitionPeakAccel - 1e-6);
  // The duration puts one bound at equality and keeps the other.
  const double T = transition_time(0.3, 0.1, 0.2);  // rate-bound: 4.5 s against sqrt(6.75)
  EXPECT_DOUBLE_EQ(T, 1.5 * 0.3 / 0.1);
  EXPECT_LE(kTransitionPeakAccel * 0.3 / (T * T), 0.2);
  const double T2 = transition_time(0.01, 0.1, 0.2);  // acceleration-bound
  EXPECT_DOUBLE_EQ(T2, std::sqrt(4.5 * 0.01 / 0.2));
  EXPECT_LE(kTransitionPeakRate * 0.01 / T2, 0.1);
  EXPECT_EQ(transition_time(0.0, 0.1, 0.2), 0.0);
  // Bearings move the short way round.
  EXPECT_NEAR(bearing_step(deg_to_rad(170.0), deg_to_rad(-170.0)), deg_to_rad(20.0), 1e-12);
}

TEST(FormationSchedule, SetpointsMoveWithinTheirBoundsWithoutAJump) {
  const double dt = 0.01;
  const auto run = run_text(two_robots(kChange, dt));
  ASSERT_EQ(run.simulator->formation_changes().size(), 1u);
  const FormationChangeEvent e = run.simulator->formation_changes()[0];
  EXPECT_NEAR(e.time, 1.0, 1e-9);
  // l: 0.15 m at 0.1 m/s (2.25 s); psi: 30 deg at 30 deg/s (1.5 s), at 60 deg/s^2 (sqrt(4.5 * 0.5 / ...)).
  EXPECT_NEAR(e.duration, std::max(transition_time(0.15, 0.1, 0.2), transition_time(deg_to_rad(30.0), deg_to_rad(30.0), deg_to_rad(60.0))), 1e-12);
  const auto s = samples(run);
  const double bounds[2][2] = {{0.1, 0.2}, {deg_to_rad(30.0), deg_to_rad(60.0)}};
  const double from[2] = {0.2, kPi}, to[2] = {0.35, deg_to_rad(150.0)};
  for (int c = 0; c < 2; ++c) {
    const auto& v = s[static_cast<std::size_t>(c)];
    ASSERT_GT(v.size(), 700u);
    EXPECT_EQ(std::abs(wrap_angle(v[100].setpoint - from[c])), 0.0) << "unchanged at the step it fires";
    EXPECT_NEAR(wrap_angle(v.back().setpoint - to[c]), 0.0, 1e-15) << "the new value, exactly, at the end";
    double peak_rate = 0.0, peak_accel = 0.0;
    for (std::size_t i = 1; i + 1 < v.size(); ++i) {
      const double d1 = wrap_angle(v[i + 1].setpoint - v[i].setpoint), d0 = wrap_angle(v[i].setpoint - v[i - 1].setpoint);
      peak_rate = std::max(peak_rate, std::abs(d1) / dt);
      peak_accel = std::max(peak_accel, std::abs(d1 - d0) / (dt * dt));
    }
    EXPECT_LE(peak_rate, bounds[c][0] * (1 + 1e-9)) << "constraint " << c;
    EXPECT_LE(peak_accel, bounds[c][1] * (1 + 1e-6)) << "constraint " << c;
    EXPECT_GT(peak_rate, 0.5 * bounds[c][0] * (c == 0 ? 1.0 : 0.5));  // it did move
  }
  for (const RobotRow& row : run.recorder->robots()) {
    ASSERT_TRUE(std::isfinite(row.frame.command.v) && std::isfinite(row.frame.command.omega));
    ASSERT_TRUE(std::isfinite(row.frame.applied.v) && std::isfinite(row.frame.applied.omega));
  }
}

/// Largest |e(t) - e(t_end) exp(-k (t - t_end))| / |e(t_end)| of constraint c after the transition.
double decay_deviation(double dt, int c, double k) {
  const auto run = run_text(two_robots(kChange, dt));
  const FormationChangeEvent e = run.simulator->formation_changes().at(0);
  const double t_end = e.time + e.duration;
  const auto all = samples(run);
  const auto& v = all[static_cast<std::size_t>(c)];
  const auto first = static_cast<std::size_t>(std::llround(t_end / dt)) + 1;  // the first step after the end
  const double t_first = static_cast<double>(first) * dt;
  const double e0 = wrap_angle(v[first].setpoint - v[first].value);
  EXPECT_GT(std::abs(e0), 1e-4) << "the transition leaves an error behind it (the law has no feed-forward of the set-point's rate)";
  double worst = 0.0;
  for (std::size_t i = first; i < v.size(); ++i) {
    const double t = static_cast<double>(i) * dt;
    const double err = wrap_angle(v[i].setpoint - v[i].value);
    worst = std::max(worst, std::abs(err - e0 * std::exp(-k * (t - t_first))));
  }
  return worst / std::abs(e0);
}

TEST(FormationSchedule, AfterTheChangeTheErrorDecaysAsTheClosedLoop) {
  for (int c = 0; c < 2; ++c) {
    const double k = c == 0 ? 2.0 : 1.5;
    const double coarse = decay_deviation(0.01, c, k), fine = decay_deviation(0.005, c, k);
    EXPECT_LT(coarse, 0.03) << "constraint " << c;
    EXPECT_GT(coarse / fine, 1.6) << "constraint " << c << ": the deviation is the hold's, O(dt)";
    EXPECT_LT(coarse / fine, 2.5) << "constraint " << c;
  }
}

TEST(FormationSchedule, EventsFireAtTheirSteps) {
  // A dropout of r3 at 2 s moves r2's set-point: it fires at the dropout's step.
  const std::string three =
      "name: schedule\nsimulation: {dt: 0.01, duration: 4}\nworld: {target: null}\n"
      "robots:\n  - {name: r1, pose: [0, 0, 0]}\n  - {name: r2, pose: setpoints}\n  - {name: r3, pose: setpoints}\n"
      "leader:\n  reference: {type: line, speed: 0.2}\n  tracking: {type: kanayama}\n"
      "formation:\n  followers:\n"
      "    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 150}}\n"
      "    - {robot: r3, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 210}}\n"
      "faults: {dropouts: {dropouts: [{robot: r3, time: 2.0}]}}\n"
      "formation_schedule:\n  - {on: dropout, robot: r3, setpoints: {r2: {psi_deg: 180}}}\n";
  const auto run = run_text(three);
  ASSERT_EQ(run.simulator->formation_changes().size(), 1u);
  EXPECT_NEAR(run.simulator->formation_changes()[0].time, run.simulator->dropout_events().at(0).time, 1e-12);

  // The paper's limit cycle: a change on entering the cycle and one on leaving it, each at the first step of the new mode.
  LoadOptions options;
  options.overrides.push_back(parse_override(
      "formation_schedule=[{on: cycle_enter, setpoints: {r2: {l: 0.25}}}, {on: cycle_leave, setpoints: {r2: {l: 0.2}}}]"));
  const Scenario paper =
      load_scenario_file(std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml", experiments::strategies(), options);
  const auto p = experiments::simulate(paper, experiments::strategies());
  ASSERT_EQ(p.simulator->formation_changes().size(), 2u);
  double entered = -1.0, left = -1.0;
  ReferenceMode last = ReferenceMode::to_target;
  for (const LeaderRow& row : p.recorder->leader()) {
    if (row.frame.reference.mode == ReferenceMode::avoiding && last != ReferenceMode::avoiding && entered < 0) entered = row.t;
    if (row.frame.reference.mode != ReferenceMode::avoiding && last == ReferenceMode::avoiding && left < 0 &&
        row.t > p.simulator->formation_changes()[0].time + p.simulator->formation_changes()[0].duration)
      left = row.t;
    last = row.frame.reference.mode;
  }
  EXPECT_NEAR(p.simulator->formation_changes()[0].time, entered, 1e-12);
  EXPECT_NEAR(p.simulator->formation_changes()[1].time, left, 1e-12);
  EXPECT_EQ(p.summary.status, RunStatus::reached);
}

TEST(FormationSchedule, NarrowFiresBeforeAGapAndClearBehindIt) {
  // Two walls 0.4 m apart from x = 2 to 3 m; side by side the pair is 0.4 m wide
  // (r2's centre 0.3 m to the side, and a footprint radius each side), 0.5 m with the margin.
  const std::string text =
      "name: schedule\nsimulation: {dt: 0.01, duration: 20}\nworld:\n  target: null\n  obstacles:\n"
      "    - {type: box, center: [2.5, 0.35], size: [1.0, 0.3]}\n    - {type: box, center: [2.5, -0.35], size: [1.0, 0.3]}\n"
      "robots:\n  - {name: r1, pose: [0, 0, 0]}\n  - {name: r2, pose: setpoints}\n"
      "leader:\n  reference: {type: line, speed: 0.2}\n  tracking: {type: kanayama}\n"
      "formation:\n  followers:\n    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 90}}\n"
      "formation_schedule:\n"
      "  - {on: narrow, look_ahead: 1.0, margin: 0.1, setpoints: {r2: {psi_deg: 180}}}\n"
      "  - {on: clear, look_ahead: 0.5, margin: 0.1, setpoints: {r2: {psi_deg: 90}}}\n";
  const auto run = run_text(text);
  ASSERT_EQ(run.simulator->formation_changes().size(), 2u);
  // The reference is at x = 0.2 t; the walls begin at x = 2: narrow fires when the
  // look-ahead's end reaches x = 2 m (t = 5 s), where the free width is 0.4 m < 0.5 m.
  EXPECT_NEAR(run.simulator->formation_changes()[0].time, 5.0, 0.011);
  // Clear: the whole formation out (r2, straight behind now, its footprint's rear past x = 3 m), and the look-ahead free.
  const double t_clear = run.simulator->formation_changes()[1].time;
  double rear = 0.0;
  for (const RobotRow& row : run.recorder->robots())
    if (row.robot == 1 && std::abs(row.t - t_clear) < 1e-9) rear = row.frame.pose.x - 0.05;
  EXPECT_NEAR(rear, 3.0, 0.2 * 0.01 * 1.5);
  EXPECT_GT(t_clear, 16.5);
}

TEST(FormationSchedule, ResolvedFileReloadsToTheSameRun) {
  const Scenario sc = load_scenario_text(two_robots(kChange), "schedule.yaml", experiments::strategies());
  const std::string resolved = write_scenario_yaml(sc);
  const Scenario again = load_scenario_text(resolved, "resolved.yaml", experiments::strategies());
  EXPECT_EQ(write_scenario_yaml(again), resolved);
  const auto a = experiments::simulate(sc, experiments::strategies());
  const auto b = experiments::simulate(again, experiments::strategies());
  EXPECT_EQ(a.trajectory_hash, b.trajectory_hash);
}

TEST(FormationSchedule, ValidationRefusesRatesTheDriveCannotFollow) {
  // 0.2 m/s of reference and 0.1 + 0.35 * 0.35 m/s of set-point motion (T = 2.25 s) against v_max 0.3 m/s.
  try {
    load_scenario_text(two_robots(kChange, 0.01, "{v_max: 0.3}"), "schedule.yaml", experiments::strategies());
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    ASSERT_FALSE(e.issues().empty());
    EXPECT_EQ(e.issues()[0].key, "formation_schedule[0].psi_rate_max_deg");  // the tangential part l psi' dominates
    EXPECT_EQ(e.issues()[0].kind, ErrorKind::infeasible);
  }
  // The same change with room enough is accepted.
  EXPECT_NO_THROW(load_scenario_text(two_robots(kChange, 0.01, "{v_max: 0.5, accel_max: 2}"), "schedule.yaml",
                                     experiments::strategies()));
}

TEST(FormationSchedule, WithoutAScheduleNothingChanges) {
  const Scenario sc = load_scenario_text(two_robots("[]"), "schedule.yaml", experiments::strategies());
  EXPECT_TRUE(sc.teams[0].schedule.empty());
  const auto run = experiments::simulate(sc, experiments::strategies());
  EXPECT_TRUE(run.simulator->formation_changes().empty());
  EXPECT_EQ(write_scenario_yaml(sc).find("formation_schedule"), std::string::npos);
}

/// Three robots in a wedge: r2 and r3 keep l-psi to r1 at 150 and 210 deg
/// (k_l = 2, k_psi = 1.5); at 2 s `change` gives a new graph. The leader
/// turns left on a circle of 2 m at 0.2 m/s (so the old laws lag their
/// set-points a little, and r1 and r2 move differently); exact arcs, no target.
std::string wedge(const std::string& change, double dt = 0.01, double duration = 12.0) {
  std::ostringstream s;
  s << "name: graph\nsimulation: {dt: " << dt << ", duration: " << duration
    << ", integrator: exact}\nworld: {target: null}\n"
       "robots:\n  - {name: r1, pose: [0, 0, 0]}\n  - {name: r2, pose: setpoints}\n  - {name: r3, pose: setpoints}\n"
       "leader:\n  reference: {type: circle, speed: 0.2, radius: 2.0}\n  tracking: {type: kanayama}\n"
       "formation:\n  followers:\n"
       "    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 150, k_l: 2, k_psi: 1.5}}\n"
       "    - {robot: r3, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 210, k_l: 2, k_psi: 1.5}}\n"
       "formation_schedule:\n"
    << change << "\n";
  return s.str();
}

// At 2 s r3 leaves its place beside r2 for one 0.25 m behind it: a chain r1 <- r2 <- r3.
const char* kToChain =
    "  - {at: 2.0, l_rate_max: 0.1, l_accel_max: 0.2, psi_rate_max_deg: 30, psi_accel_max_deg: 60,\n"
    "     followers: [{robot: r3, leaders: [r2], law: {type: separation_bearing, l: 0.25, psi_deg: 180, k_l: 2, k_psi: 1.5}}]}";

/// The constraints of a follower to a leader (label indices), in constraint order.
std::vector<std::size_t> slots(const Simulator& sim, int follower, int leader) {
  std::vector<std::size_t> out;
  const auto& labels = sim.constraint_labels();
  for (std::size_t c = 0; c < labels.size(); ++c)
    if (labels[c].follower == follower && labels[c].leader == leader) out.push_back(c);
  return out;
}

/// Every recorded (t, sample) of constraint `c`, in step order.
std::vector<std::pair<double, ConstraintSample>> rows_of(const experiments::RunResult& run, std::size_t c) {
  std::vector<std::pair<double, ConstraintSample>> out;
  for (const ConstraintRow& row : run.recorder->constraints())
    if (static_cast<std::size_t>(row.constraint) == c) out.emplace_back(row.t, row.sample);
  return out;
}

TEST(FormationScheduleGraph, ANewLawStartsWhereItMeasuresAndFollowsTheTrapezoid) {
  const double dt = 0.01;
  const auto run = run_text(wedge(kToChain, dt));
  const Simulator& sim = *run.simulator;
  ASSERT_EQ(sim.formation_changes().size(), 1u);
  ASSERT_EQ(sim.graph_changes().size(), 1u);
  const GraphChangeEvent g = sim.graph_changes()[0];
  EXPECT_EQ(g.follower, 2);
  EXPECT_EQ(g.from, 0);
  EXPECT_EQ(g.to, 1);
  EXPECT_NEAR(g.time, 2.0, 1e-9);
  const double t0 = g.time, T = sim.formation_changes()[0].duration;
  // formation.csv's rows: r3's constraints to r1 until the change, to r2 from it.
  const std::vector<std::size_t> old_slots = slots(sim, 2, 0), new_slots = slots(sim, 2, 1);
  ASSERT_EQ(old_slots.size(), 2u);
  ASSERT_EQ(new_slots.size(), 2u);
  for (std::size_t c : old_slots) {
    const auto rows = rows_of(run, c);
    ASSERT_FALSE(rows.empty());
    EXPECT_NEAR(rows.back().first, t0 - dt, 1e-9) << "the old constraint's last row is the step before the change";
  }
  const double from_l = rows_of(run, new_slots[0]).front().second.value;
  const double from_psi = rows_of(run, new_slots[1]).front().second.value;
  // What r3 measures to r2 in the wedge: about 0.3 m, beside r2 rather than
  // behind it (a law started at its own set-points would start 70 deg off).
  EXPECT_NEAR(from_l, 0.3, 0.03);
  EXPECT_GT(std::abs(bearing_step(from_psi, kPi)), deg_to_rad(60.0));
  // The transition's duration, from what it measured to the law's values.
  EXPECT_NEAR(T, std::max(transition_time(0.25 - from_l, 0.1, 0.2),
                          transition_time(bearing_step(from_psi, kPi), deg_to_rad(30.0), deg_to_rad(60.0))),
              1e-12);
  for (std::size_t q = 0; q < 2; ++q) {
    const bool bearing = q == 1;
    const auto rows = rows_of(run, new_slots[q]);
    ASSERT_NEAR(rows.front().first, t0, 1e-9) << "the new constraint's first row is the change's step";
    // No error at the change: its set-point is what it measures there, exactly.
    EXPECT_EQ(rows[0].second.setpoint, rows[0].second.value);
    // One step later the error is at most what one step's motion gives (0.2 m/s x dt, at l = 0.3 m for psi).
    const double e1 = bearing ? wrap_angle(rows[1].second.value - rows[1].second.setpoint) : rows[1].second.value - rows[1].second.setpoint;
    EXPECT_LT(std::abs(e1), bearing ? 0.2 * dt / 0.3 : 0.2 * dt) << "constraint " << q;
    // Its set-points follow the trapezoid from the measured start to the law's value.
    const double from = rows[0].second.value, to = bearing ? kPi : 0.25;
    double worst = 0.0;
    for (const auto& [t, sample] : rows) {
      const double s = t - t0 >= T ? 1.0 : transition_fraction((t - t0) / T);
      const double expected = bearing ? wrap_angle(from + s * bearing_step(from, to)) : from + s * (to - from);
      worst = std::max(worst, std::abs(wrap_angle(sample.setpoint - expected)));
    }
    EXPECT_LT(worst, 1e-12) << "constraint " << q;
    EXPECT_NEAR(wrap_angle(rows.back().second.setpoint - to), 0.0, 1e-15);
  }
  // r2 keeps its law: its constraints are recorded at every step.
  for (std::size_t c : slots(sim, 1, 0)) EXPECT_EQ(rows_of(run, c).size(), static_cast<std::size_t>(std::llround(12.0 / dt)) + 1);
  // The command at the change: the new law's feedback starts at zero, and
  // its feed-forward is r2's command where the old one's was r1's: the
  // command steps by the old law's feedback and the difference of the two
  // feed-forwards (r2 runs on an outer circle than r1).
  double step_v = 0.0, step_w = 0.0, before_v = 0.0, before_w = 0.0;
  const RobotRow* last = nullptr;
  for (const RobotRow& row : run.recorder->robots()) {
    if (row.robot != 2) continue;
    if (last != nullptr) {
      const double dv = std::abs(row.frame.command.v - last->frame.command.v);
      const double dw = std::abs(row.frame.command.omega - last->frame.command.omega);
      if (std::abs(row.t - t0) < 1e-9) {
        step_v = dv;
        step_w = dw;
      } else if (row.t > 1.0 && row.t < t0) {
        before_v = std::max(before_v, dv);
        before_w = std::max(before_w, dw);
      }
    }
    last = &row;
  }
  EXPECT_LT(step_v, 1e-3) << "v steps by " << step_v << " m/s at the change";
  EXPECT_LT(step_w, 1e-3) << "omega steps by " << step_w << " rad/s at the change";
  std::printf("[ measured ] at the change r3's command steps by %.3g m/s, %.3g rad/s (before it, at most %.3g m/s, %.3g rad/s a step)\n",
              step_v, step_w, before_v, before_w);
}

/// Largest |e(t) - e(t_first) exp(-k (t - t_first))| / |e(t_first)| of r3's new constraint q after the transition.
double graph_decay_deviation(double dt, std::size_t q, double k) {
  const auto run = run_text(wedge(kToChain, dt, 14.0));
  const FormationChangeEvent e = run.simulator->formation_changes().at(0);
  const auto rows = rows_of(run, slots(*run.simulator, 2, 1).at(q));
  const double t_end = e.time + e.duration;
  std::size_t first = 0;
  while (first < rows.size() && rows[first].first <= t_end) ++first;
  const double t_first = rows.at(first).first;
  auto error = [&](std::size_t i) {
    const ConstraintSample& s = rows[i].second;
    return q == 1 ? wrap_angle(s.setpoint - s.value) : s.setpoint - s.value;
  };
  const double e0 = error(first);
  EXPECT_GT(std::abs(e0), 1e-4) << "the transition leaves an error behind it";
  double worst = 0.0;
  for (std::size_t i = first; i < rows.size(); ++i)
    worst = std::max(worst, std::abs(error(i) - e0 * std::exp(-k * (rows[i].first - t_first))));
  return worst / std::abs(e0);
}

TEST(FormationScheduleGraph, AfterTheTransitionTheNewLawsErrorDecaysAtItsRate) {
  for (std::size_t q = 0; q < 2; ++q) {
    const double k = q == 0 ? 2.0 : 1.5;
    const double coarse = graph_decay_deviation(0.01, q, k), fine = graph_decay_deviation(0.005, q, k);
    EXPECT_LT(coarse, 0.05) << "constraint " << q;
    EXPECT_GT(coarse / fine, 1.6) << "constraint " << q << ": the deviation is the hold's, O(dt)";
    EXPECT_LT(coarse / fine, 2.5) << "constraint " << q;
  }
}

TEST(FormationScheduleGraph, SummaryListsTheRewiringAndTheConstraintsItEndsAndStarts) {
  const auto run = run_text(wedge(kToChain));
  const nlohmann::json j = nlohmann::json::parse(experiments::summary_json(run));
  ASSERT_TRUE(j.contains("rewirings"));
  ASSERT_EQ(j["rewirings"].size(), 1u);
  const nlohmann::json& w = j["rewirings"][0];
  EXPECT_NEAR(w["time"].get<double>(), 2.0, 1e-9);
  EXPECT_EQ(w["robot"], "r3");
  EXPECT_EQ(w["from"], "r1");
  EXPECT_EQ(w["to"], "r2");
  EXPECT_EQ(w["cause"], "formation_change");
  EXPECT_EQ(w["law"], "separation_bearing");
  EXPECT_TRUE(j["handovers"].empty());
  ASSERT_EQ(j["formation_changes"].size(), 1u);
  EXPECT_EQ(j["formation_changes"][0]["followers"][0]["robot"], "r3");
  EXPECT_EQ(j["formation_changes"][0]["followers"][0]["leaders"][0], "r2");
  int ended = 0, started = 0;
  for (const nlohmann::json& c : j["formation"]) {
    if (c["follower"] == "r3" && c["leader"] == "r1") {
      EXPECT_NEAR(c["ended"].get<double>(), 2.0, 1e-9);
      EXPECT_TRUE(c["started"].is_null());
      ++ended;
    }
    if (c["follower"] == "r3" && c["leader"] == "r2") {
      EXPECT_NEAR(c["started"].get<double>(), 2.0, 1e-9);
      EXPECT_TRUE(c["ended"].is_null());
      ++started;
    }
  }
  EXPECT_EQ(ended, 2);
  EXPECT_EQ(started, 2);
  // String stability is measured on the start's graph: r3 leaves it at its rewiring, r2 stays.
  ASSERT_EQ(j["string_stability"].size(), 1u);
  int checked = 0;
  for (const nlohmann::json& r : j["string_stability"][0]["robots"]) {
    if (r["robot"] == "r3") {
      EXPECT_NEAR(r["ended"].get<double>(), 2.0, 1e-9);
      ++checked;
    }
    if (r["robot"] == "r2") {
      EXPECT_TRUE(r["ended"].is_null());
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2);
}

TEST(FormationScheduleGraph, APresetChangeExpandsByThePresetsOwnExpanderAndReloads) {
  // The paper's three robots keep SB12C_SB13C; at 2 s they become SB12C_SB23C (r3 behind r2).
  const std::string text =
      "name: preset\nsimulation: {dt: 0.01, duration: 8}\nworld: {target: null}\n"
      "robots:\n  - {name: r1, pose: [0, 0, 0]}\n  - {name: r2, pose: setpoints}\n  - {name: r3, pose: setpoints}\n"
      "leader:\n  reference: {type: line, speed: 0.2}\n  tracking: {type: kanayama}\n"
      "formation: {preset: SB12C_SB13C, l12: 0.3, psi12_deg: 150, l13: 0.3, psi13_deg: 210}\n"
      "formation_schedule:\n  - {at: 2.0, psi_rate_max_deg: 30, preset: SB12C_SB23C, l12: 0.3, psi12_deg: 180, l23: 0.25, psi23_deg: 180}\n";
  const Scenario sc = load_scenario_text(text, "preset.yaml", experiments::strategies());
  ASSERT_EQ(sc.teams[0].schedule.size(), 1u);
  const FormationChange& c = sc.teams[0].schedule[0];
  // The one expander: the registry's preset gives these followers.
  ParamValues values = default_values(experiments::strategies().formation_presets.at("SB12C_SB23C").params);
  values["l12"] = 0.3;
  values["psi12_deg"] = 180.0;
  values["l23"] = 0.25;
  values["psi23_deg"] = 180.0;
  const auto expected = experiments::strategies().formation_presets.at("SB12C_SB23C").expand(values, experiments::strategies().formations);
  ASSERT_EQ(c.followers.size(), expected.size());
  for (std::size_t e = 0; e < expected.size(); ++e) {
    EXPECT_EQ(c.followers[e].robot, expected[e].robot);
    EXPECT_EQ(c.followers[e].leaders, expected[e].leaders);
    EXPECT_EQ(c.followers[e].law.type, expected[e].law.type);
    ASSERT_EQ(c.followers[e].law.params.size(), expected[e].law.params.size());
    for (const auto& [name, value] : expected[e].law.params) {
      const auto it = c.followers[e].law.params.find(name);
      ASSERT_NE(it, c.followers[e].law.params.end()) << name;
      EXPECT_EQ(it->second.index(), value.index()) << name;
      if (std::holds_alternative<double>(value)) {
        EXPECT_EQ(std::get<double>(it->second), std::get<double>(value)) << name;
      }
    }
  }
  const auto run = experiments::simulate(sc, experiments::strategies());
  ASSERT_EQ(run.simulator->graph_changes().size(), 2u);
  EXPECT_EQ(run.simulator->graph_changes()[1].follower, 2);
  EXPECT_EQ(run.simulator->graph_changes()[1].to, 1);
  // The resolved file gives the expanded graph and reloads to the same run, bit for bit.
  const std::string resolved = write_scenario_yaml(sc);
  EXPECT_EQ(resolved.find("SB12C_SB23C"), std::string::npos);
  const Scenario again = load_scenario_text(resolved, "resolved.yaml", experiments::strategies());
  EXPECT_EQ(write_scenario_yaml(again), resolved);
  EXPECT_EQ(experiments::simulate(again, experiments::strategies()).trajectory_hash, run.trajectory_hash);
  // A graph change with set-points besides also reloads to the same run.
  const Scenario both = load_scenario_text(
      wedge("  - {at: 2.0, psi_rate_max_deg: 30, setpoints: {r2: {psi_deg: 180}},\n"
            "     followers: [{robot: r3, leaders: [r2], law: {type: separation_bearing, l: 0.25, psi_deg: 180}}]}"),
      "both.yaml", experiments::strategies());
  const Scenario both_again = load_scenario_text(write_scenario_yaml(both), "resolved.yaml", experiments::strategies());
  EXPECT_EQ(experiments::simulate(both, experiments::strategies()).trajectory_hash,
            experiments::simulate(both_again, experiments::strategies()).trajectory_hash);
}

TEST(FormationScheduleGraph, ACycleThroughLawsThatNeedCommandsIsRefused) {
  // r3 follows r2 from the start; a change that makes r2 follow r3 closes a cycle through the kept r3.
  const std::string text =
      "name: cycle\nsimulation: {dt: 0.01, duration: 8}\nworld: {target: null}\n"
      "robots:\n  - {name: r1, pose: [0, 0, 0]}\n  - {name: r2, pose: setpoints}\n  - {name: r3, pose: setpoints}\n"
      "leader:\n  reference: {type: line, speed: 0.2}\n  tracking: {type: kanayama}\n"
      "formation:\n  followers:\n"
      "    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 180}}\n"
      "    - {robot: r3, leaders: [r2], law: {type: separation_bearing, l: 0.3, psi_deg: 180}}\n"
      "formation_schedule:\n"
      "  - {at: 1.0, followers: [{robot: r3, leaders: [r1], law: {type: separation_bearing, l: 0.6, psi_deg: 180}}]}\n"
      "  - {at: 2.0, followers: [{robot: r2, leaders: [r3], law: {type: separation_bearing, l: 0.3, psi_deg: 180}}]}\n";
  // After the first change r3 follows r1, so the second change is a chain r1 <- r3 <- r2 whose leader comes after it.
  try {
    load_scenario_text(text, "cycle.yaml", experiments::strategies());
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    ASSERT_FALSE(e.issues().empty());
    EXPECT_EQ(e.issues()[0].key, "formation_schedule[1].followers[0].leaders");
    EXPECT_NE(e.issues()[0].reason.find("does not come before"), std::string::npos) << e.issues()[0].reason;
  }
  // Without the first change it is a cycle through r3's kept law, named as one.
  std::string two = text;
  two.erase(two.find("  - {at: 1.0"), two.find("  - {at: 2.0") - two.find("  - {at: 1.0"));
  try {
    load_scenario_text(two, "cycle.yaml", experiments::strategies());
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    ASSERT_FALSE(e.issues().empty());
    EXPECT_EQ(e.issues()[0].key, "formation_schedule[0].followers[0].leaders");
    EXPECT_NE(e.issues()[0].reason.find("cycle: 'r2' follows 'r3', 'r3' follows 'r2'"), std::string::npos) << e.issues()[0].reason;
  }
}

TEST(FormationScheduleGraph, ANewLawReplacesADropoutFallbackOrFallsBackAtOnce) {
  // A chain r1 <- r2 <- r3; r2 stops at 1 s, so r3 falls back to r1 (its ancestor).
  const std::string base =
      "name: fallback\nsimulation: {dt: 0.01, duration: 4, integrator: exact}\nworld: {target: null}\n"
      "robots:\n  - {name: r1, pose: [0, 0, 0]}\n  - {name: r2, pose: setpoints}\n  - {name: r3, pose: setpoints}\n"
      "leader:\n  reference: {type: line, speed: 0.2}\n  tracking: {type: kanayama}\n"
      "formation:\n  followers:\n"
      "    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 150}}\n"
      "    - {robot: r3, leaders: [r2], law: {type: separation_bearing, l: 0.3, psi_deg: 180}}\n"
      "faults: {dropouts: {dropouts: [{robot: r2, time: 1.0, mode: leave}]}}\n"
      "formation_schedule:\n";
  // At 2 s a change gives r3 a law to r1: it leaves its fallback for it.
  {
    const auto run = run_text(base + "  - {at: 2.0, followers: [{robot: r3, leaders: [r1], law: {type: separation_bearing, l: 0.5, psi_deg: 180}}]}\n");
    ASSERT_EQ(run.simulator->fallback_events().size(), 1u);
    EXPECT_NEAR(run.simulator->fallback_events()[0].time, 1.0, 1e-9);
    ASSERT_EQ(run.simulator->graph_changes().size(), 1u);
    EXPECT_EQ(run.simulator->graph_changes()[0].from, 0) << "it followed r1 on its fallback";
    EXPECT_EQ(run.simulator->active_fallback(2), -1);
    for (const RobotRow& row : run.recorder->robots())
      if (row.robot == 2) {
        EXPECT_EQ((row.frame.fault_flags & kFaultFallback) != 0, row.t >= 1.0 - 1e-9 && row.t < 2.0 - 1e-9) << row.t;
      }
  }
  // A change that gives r3 a law to the stopped r2 again: it falls back at once (to r1).
  {
    const auto run = run_text(base + "  - {at: 2.0, followers: [{robot: r3, leaders: [r2], law: {type: separation_bearing, l: 0.4, psi_deg: 180}}]}\n");
    ASSERT_EQ(run.simulator->fallback_events().size(), 2u);
    const FallbackEvent& again = run.simulator->fallback_events()[1];
    EXPECT_NEAR(again.time, 2.0, 1e-9);
    EXPECT_EQ(again.lost, 1);
    EXPECT_EQ(again.leader, 0);
    EXPECT_EQ(run.simulator->active_fallback(2), 1);
  }
}

TEST(FormationScheduleGraph, TheTunerDifferentiatesAGraphChangeByCentralDifferences) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("lcform_schedule_tune_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // r2 and r3 start off their set-points, so that the gains act before the change.
  std::string scenario = wedge(kToChain, 0.01, 6.0);
  scenario.replace(scenario.find("{name: r2, pose: setpoints}"), 27, "{name: r2, pose: [-0.28, 0.2, 0.1]}");
  scenario.replace(scenario.find("{name: r3, pose: setpoints}"), 27, "{name: r3, pose: [-0.36, -0.1, -0.1]}");
  std::ofstream(dir / "wedge.yaml") << scenario;
  const std::string text = "name: t\nseed: 3\nhorizon_tail: 0.5\nbackend: {type: ceres, max_iterations: 5, threads: 1}\nparameters:\n"
                           "  - {key: 'formation.followers[r3].law.k_l', min: 0.5, max: 8}\n"
                           "  - {key: 'formation.followers[r2].law.k_psi', min: 0.5, max: 8}\n"
                           "train: {scenarios: [" + (dir / "wedge.yaml").string() + "]}\n"
                           "test: {scenarios: [" + (dir / "wedge.yaml").string() + "]}\ncost: {tracking: 1, formation: 1}\n";
  const tuning::TuningSpec spec = tuning::load_tuning_text(text, "t.yaml", dir.string());
  tuning::TuningProblem problem = tuning::build_problem(spec, experiments::strategies());
  fs::remove_all(dir);
  ASSERT_EQ(problem.parameters.size(), 2u);
  for (const auto& p : problem.parameters) EXPECT_FALSE(p.automatic);
  const tuning::ParameterBinding& b = problem.train->members()[0].bindings[0];
  EXPECT_NE(b.numeric_reason.find("formation_schedule"), std::string::npos) << b.numeric_reason;
  std::vector<double> x;
  for (const auto& p : problem.parameters) x.push_back(p.initial * 1.05);
  const tuning::SetEvaluation e = problem.train->evaluate(x.data(), true);
  ASSERT_TRUE(e.ok);
  ASSERT_TRUE(std::isfinite(e.cost));
  // One cost per constraint label: the start's four and the change's two.
  ASSERT_EQ(e.constraint_cost.at(0).size(), 6u);
  for (double cc : e.constraint_cost[0]) EXPECT_TRUE(std::isfinite(cc));
  // The gradient 2 J^T r from the tuner's numeric Jacobian against central differences of the cost.
  testing::expect_cost_gradient_matches(problem, x, 1e-3, 0.0, /*depends=*/true);
}

std::string reconfigure_path() { return std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/reconfigure.yaml"; }

TEST(FormationSchedule, ReconfigureBecomesAColumnOpensAgainAndHandsOver) {
  const Scenario sc = load_scenario_file(reconfigure_path(), experiments::strategies());
  const auto run = experiments::simulate(sc, experiments::strategies());
  EXPECT_EQ(run.summary.status, RunStatus::reached);
  EXPECT_FALSE(run.simulator->first_collision_time().has_value());
  const auto& changes = run.simulator->formation_changes();
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(sc.teams[0].schedule[0].trigger, ScheduleTrigger::narrow);
  EXPECT_EQ(sc.teams[0].schedule[1].trigger, ScheduleTrigger::clear);
  // In the corridor (x from 2.5 to 4.5 m, inner faces at |y| = 0.25 m) every robot is in the column.
  double worst = 0.0;
  for (const RobotRow& row : run.recorder->robots())
    if (row.frame.pose.x > 2.5 && row.frame.pose.x < 4.5) worst = std::max(worst, std::abs(row.frame.pose.y));
  EXPECT_LT(worst, 0.2);
  EXPECT_GT(changes[0].time + changes[0].duration, 0.0);
  EXPECT_LT(changes[0].time + changes[0].duration, 2.5 / 0.2);  // the column is formed before the leader enters
  // One hand-over, r1 to r2, at the dropout's time.
  const auto& handovers = run.simulator->handover_events();
  ASSERT_EQ(handovers.size(), 1u);
  EXPECT_EQ(handovers[0].from, 0);
  EXPECT_EQ(handovers[0].to, 1);
  EXPECT_NEAR(handovers[0].time, 36.0, 1e-9);
  EXPECT_TRUE(handovers[0].reference_moved);
  EXPECT_EQ(run.simulator->team_leader(0), 1);
  // The reference starts at the new leader's pose and moves at most speed x dt a step, before and after.
  const double step_max = 0.2 * sc.simulation.dt * (1 + 1e-9);
  const LeaderRow* previous = nullptr;
  int checked = 0;
  for (const LeaderRow& row : run.recorder->leader()) {
    if (std::abs(row.t - handovers[0].time) < 1e-9) {
      for (const RobotRow& r : run.recorder->robots())
        if (r.robot == 1 && std::abs(r.t - row.t) < 1e-9) {
          EXPECT_LE(std::hypot(row.frame.reference.pose.x - r.frame.pose.x, row.frame.reference.pose.y - r.frame.pose.y), step_max);
          ++checked;
        }
    } else if (previous != nullptr) {
      EXPECT_LE(std::hypot(row.frame.reference.pose.x - previous->frame.reference.pose.x,
                           row.frame.reference.pose.y - previous->frame.reference.pose.y),
                step_max)
          << "t = " << row.t;
    }
    previous = &row;
  }
  EXPECT_EQ(checked, 1);
  // The former leader's followers keep l-psi to the new leader (fallbacks at the hand-over).
  int rewired = 0;
  for (const FallbackEvent& f : run.simulator->fallback_events()) {
    EXPECT_NEAR(f.time, 36.0, 1e-9);
    EXPECT_EQ(f.lost, 0);
    EXPECT_EQ(f.leader, 1);
    ++rewired;
  }
  EXPECT_EQ(rewired, 3);  // r3, r4, r5
  for (const RobotRow& row : run.recorder->robots()) {
    ASSERT_TRUE(std::isfinite(row.frame.command.v) && std::isfinite(row.frame.command.omega)) << row.t;
  }
  // The column is a chain: on narrow r3, r4, r5 each follow the robot ahead
  // (r2, r3, r4), on clear they follow r1 again; each new law starts with no error.
  const auto& graph = run.simulator->graph_changes();
  ASSERT_EQ(graph.size(), 6u);
  for (int e = 0; e < 6; ++e) {
    const GraphChangeEvent& g = graph[static_cast<std::size_t>(e)];
    const bool column = e < 3;
    EXPECT_EQ(g.change, column ? 0 : 1);
    EXPECT_NEAR(g.time, changes[column ? 0 : 1].time, 1e-12);
    EXPECT_EQ(g.follower, 2 + e % 3);
    EXPECT_EQ(column ? g.to : g.from, 1 + e % 3) << "the robot ahead";
    EXPECT_EQ(column ? g.from : g.to, 0) << "the leader";
  }
  std::map<long long, double> r4_x;  // per step: r4's x [m]
  for (const RobotRow& r : run.recorder->robots())
    if (r.robot == 3) r4_x[std::llround(r.t / sc.simulation.dt)] = r.frame.pose.x;
  std::set<int> leaders_in_corridor;  // r4's leaders in its formation.csv rows while it is in the corridor
  std::map<std::size_t, bool> first_seen;
  const auto& labels = run.simulator->constraint_labels();
  for (const ConstraintRow& row : run.recorder->constraints()) {
    const ConstraintLabel& label = labels[static_cast<std::size_t>(row.constraint)];
    if (static_cast<std::size_t>(row.constraint) >= run.simulator->start_constraints() && !first_seen[static_cast<std::size_t>(row.constraint)]) {
      first_seen[static_cast<std::size_t>(row.constraint)] = true;
      EXPECT_EQ(row.sample.setpoint, row.sample.value) << "a new law starts where it measures (t = " << row.t << ")";
    }
    if (label.follower != 3) continue;
    const double x = r4_x.at(std::llround(row.t / sc.simulation.dt));
    if (x > 2.5 && x < 4.5) leaders_in_corridor.insert(label.leader);
  }
  EXPECT_EQ(first_seen.size(), 12u);  // two changes, three new laws each, two constraints each
  EXPECT_EQ(leaders_in_corridor, std::set<int>{2});
}

TEST(FormationSchedule, CompareGivesTheSameHashesWithOneAndTwoJobs) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("lcform_schedule_suite_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path suite_file = dir / "suite.yaml";
  {
    std::ofstream out(suite_file);
    out << "name: schedule_jobs\nseed: 5\nreproducible: true\nbase_scenario: " << reconfigure_path()
        << "\nmethods:\n  - {name: limit_cycle, reference: {type: limit_cycle, r_v: 0.25}}\n"
           "families:\n  - {type: perturbed, seeds: 3, obstacle_offset: 0.02, start_offset: 0.02, start_heading_deg: 1}\n";
  }
  using namespace experiments;
  const Suite suite = load_suite_file(suite_file.string(), strategies(), SuiteLoadOptions{});
  const SuiteResults one = run_suite(suite, strategies(), 1);
  const SuiteResults two = run_suite(suite, strategies(), 2);
  fs::remove_all(dir);
  ASSERT_EQ(one.episodes.size(), 3u);
  ASSERT_EQ(two.episodes.size(), 3u);
  std::set<std::string> distinct;
  for (std::size_t i = 0; i < one.episodes.size(); ++i) {
    EXPECT_EQ(one.episodes[i].trajectory_hash, two.episodes[i].trajectory_hash) << i;
    EXPECT_EQ(one.episodes[i].status, RunStatus::reached) << one.episodes[i].reason;
    distinct.insert(one.episodes[i].trajectory_hash);
  }
  EXPECT_EQ(distinct.size(), 3u);
}

}  // namespace
}  // namespace lcform
