// Formation schedules of consensus laws (docs/equations.md sections 16 and
// 17): a consensus law's offsets are set-points (kRoleDisplacementSetpoint,
// two per neighbour: dx, dy), so a schedule moves them along the trapezoid
// with the distance bounds. On a ring of six consensus followers a change of
// shape moves every offset component exactly along s(tau) (1e-12) within
// l_rate_max and l_accel_max, and after the transition each Laplacian mode of
// the new shape's error decays at the rate its eigenvalue predicts; a change
// that brings a consensus law into the graph starts it with zero error (its
// offsets at what it measures), moves them to the declared ones, and its
// error then decays at k (in the leader's frame, the start offsets are
// measured in the team leader's heading, as the law's step measures them);
// the tuner differentiates such a scenario by central differences; the
// shipped consensus_reshape.yaml becomes a line in the corridor and opens
// into the square behind it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ring_modes.hpp"
#include "lcform/testing/plugin_checks.hpp"
#include "lcform/core/formation_schedule.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/tuning/tuning_problem.hpp"
#include "lcform/tuning/tuning_spec.hpp"

#include <unistd.h>

namespace lcform {
namespace {

constexpr int kRing = 6;          // followers on the ring (the cycle graph C_6)
constexpr double kRadius = 0.3;   // [m] of the hexagon of desired head points
constexpr double kD = 0.05;       // [m] head offset
constexpr double kGain = 1.0;     // [1/s]
constexpr double kDt = 0.01;      // [s]
constexpr double kAt = 0.5;       // [s] the change's time
constexpr double kRate = 0.1;     // [m/s] l_rate_max
constexpr double kAccel = 0.2;    // [m/s^2] l_accel_max

struct Point {
  double x = 0.0, y = 0.0;
};

/// Follower i's head point on the hexagon (world frame, about the ring's centre).
Point hexagon(int i) {
  const double a = 2.0 * kPi * i / kRing;
  return {kRadius * std::cos(a), kRadius * std::sin(a)};
}

/// The shape after the change: the hexagon with every point moved by up to
/// 5 cm (seeded), so that every mode of the Laplacian is excited.
std::vector<Point> new_shape() {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::vector<Point> q(kRing);
  for (int i = 0; i < kRing; ++i) {
    const Point h = hexagon(i);
    q[static_cast<std::size_t>(i)] = {h.x + u(rng), h.y + u(rng)};
  }
  return q;
}

std::vector<Point> old_shape() {
  std::vector<Point> q(kRing);
  for (int i = 0; i < kRing; ++i) q[static_cast<std::size_t>(i)] = hexagon(i);
  return q;
}

int prev_of(int i) { return (i + kRing - 1) % kRing; }
int next_of(int i) { return (i + 1) % kRing; }

/// Follower i's offsets in `shape`: p_i - p_prev, p_i - p_next [m], as dx, dy, dx, dy.
std::vector<double> offsets_of(const std::vector<Point>& shape, int i) {
  const Point& p = shape[static_cast<std::size_t>(i)];
  const Point& a = shape[static_cast<std::size_t>(prev_of(i))];
  const Point& b = shape[static_cast<std::size_t>(next_of(i))];
  return {p.x - a.x, p.y - a.y, p.x - b.x, p.y - b.y};
}

std::string offsets_text(const std::vector<double>& o) {
  std::ostringstream s;
  s.precision(17);
  s << "[[" << o[0] << ", " << o[1] << "], [" << o[2] << ", " << o[3] << "]]";
  return s.str();
}

/// A leader on a line, and the ring at rest exactly on the hexagon (no
/// feed-forward: the ring's mean stays), world frame; at kAt the schedule
/// moves every follower's offsets to new_shape().
std::string ring_yaml(double duration) {
  const std::vector<Point> from = old_shape(), to = new_shape();
  std::ostringstream s;
  s.precision(17);
  s << "name: ring_reshape\nsimulation: {dt: " << kDt << ", duration: " << duration << ", integrator: exact}\n"
    << "world: {obstacles: []}\nrobot_defaults: {head_offset: " << kD << ", radius: 0.05}\nrobots:\n"
    << "  - {name: lead, pose: [1.5, 0, 0]}\n";
  for (int i = 0; i < kRing; ++i) {
    const Point p = from[static_cast<std::size_t>(i)];
    s << "  - {name: f" << i << ", pose: [" << p.x - kD << ", " << p.y << ", 0]}\n";
  }
  s << "leader:\n  reference: {type: line, speed: 0.2}\n  tracking: {type: kanayama}\nformation:\n  followers:\n";
  for (int i = 0; i < kRing; ++i)
    s << "    - {robot: f" << i << ", leaders: [f" << prev_of(i) << ", f" << next_of(i) << "], law: {type: consensus, k: "
      << kGain << ", feedforward: false, offsets: " << offsets_text(offsets_of(from, i)) << "}}\n";
  s << "formation_schedule:\n  - at: " << kAt << "\n    l_rate_max: " << kRate << "\n    l_accel_max: " << kAccel
    << "\n    setpoints:\n";
  for (int i = 0; i < kRing; ++i) s << "      f" << i << ": {offsets: " << offsets_text(offsets_of(to, i)) << "}\n";
  return s.str();
}

experiments::RunResult run_text(const std::string& text) {
  const Scenario sc = load_scenario_text(text, "schedule.yaml", experiments::strategies());
  return experiments::simulate(sc, experiments::strategies());
}

/// Every recorded (t, sample) of constraint `c`, in step order.
std::vector<std::pair<double, ConstraintSample>> rows_of(const experiments::RunResult& run, std::size_t c) {
  std::vector<std::pair<double, ConstraintSample>> out;
  for (const ConstraintRow& row : run.recorder->constraints())
    if (static_cast<std::size_t>(row.constraint) == c) out.emplace_back(row.t, row.sample);
  return out;
}

TEST(ConsensusSchedule, OffsetsFollowTheTrapezoidWithinTheDistanceBounds) {
  const auto run = run_text(ring_yaml(2.5));
  const Simulator& sim = *run.simulator;
  ASSERT_EQ(sim.formation_changes().size(), 1u);
  const FormationChangeEvent e = sim.formation_changes()[0];
  EXPECT_NEAR(e.time, kAt, 1e-9);
  // Constraint 4 i + 2 s + a: follower i's component a (dx, dy) to neighbour s (prev, next).
  const auto& labels = sim.constraint_labels();
  ASSERT_EQ(labels.size(), static_cast<std::size_t>(4 * kRing));
  const std::vector<Point> from_shape = old_shape(), to_shape = new_shape();
  double T = 0.0;  // every component at the distance bounds; the slowest sets the duration
  for (int i = 0; i < kRing; ++i) {
    const std::vector<double> a = offsets_of(from_shape, i), b = offsets_of(to_shape, i);
    for (int q = 0; q < 4; ++q) T = std::max(T, transition_time(b[static_cast<std::size_t>(q)] - a[static_cast<std::size_t>(q)], kRate, kAccel));
  }
  EXPECT_NEAR(e.duration, T, 1e-12);
  double fastest = 0.0;
  for (int i = 0; i < kRing; ++i) {
    const std::vector<double> a = offsets_of(from_shape, i), b = offsets_of(to_shape, i);
    for (int q = 0; q < 4; ++q) {
      const std::size_t c = static_cast<std::size_t>(4 * i + q);
      EXPECT_EQ(labels[c].follower, 1 + i);
      EXPECT_EQ(labels[c].leader, 1 + (q < 2 ? prev_of(i) : next_of(i)));
      EXPECT_EQ(labels[c].kind, q % 2 == 0 ? ConstraintKind::displacement_x : ConstraintKind::displacement_y);
      const auto rows = rows_of(run, c);
      ASSERT_EQ(rows.size(), static_cast<std::size_t>(std::llround(2.5 / kDt)) + 1);
      const double z0 = a[static_cast<std::size_t>(q)], z1 = b[static_cast<std::size_t>(q)];
      // formation.csv's set-point: the trapezoid from the old offset to the new one, exactly.
      double worst = 0.0;
      for (const auto& [t, sample] : rows) {
        const double s = t < e.time ? 0.0 : t - e.time >= T ? 1.0 : transition_fraction((t - e.time) / T);
        worst = std::max(worst, std::abs(sample.setpoint - (z0 + s * (z1 - z0))));
      }
      EXPECT_LT(worst, 1e-12) << "follower " << i << ", constraint " << q;
      EXPECT_EQ(rows.front().second.setpoint, z0);
      EXPECT_EQ(rows.back().second.setpoint, z1) << "the new offset, exactly, after the transition";
      // Each component's rate and acceleration within the distance bounds.
      double peak_rate = 0.0, peak_accel = 0.0;
      for (std::size_t k = 1; k + 1 < rows.size(); ++k) {
        const double d1 = rows[k + 1].second.setpoint - rows[k].second.setpoint;
        const double d0 = rows[k].second.setpoint - rows[k - 1].second.setpoint;
        peak_rate = std::max(peak_rate, std::abs(d1) / kDt);
        peak_accel = std::max(peak_accel, std::abs(d1 - d0) / (kDt * kDt));
      }
      EXPECT_LE(peak_rate, kRate * (1 + 1e-9)) << "follower " << i << ", constraint " << q;
      EXPECT_LE(peak_accel, kAccel * (1 + 1e-6)) << "follower " << i << ", constraint " << q;
      fastest = std::max({fastest, peak_rate / kRate, peak_accel / kAccel});
    }
  }
  EXPECT_GT(fastest, 0.95) << "the slowest component meets one of its bounds";
  // summary.json's formation_changes gives each follower's new offsets as points.
  const nlohmann::json j = nlohmann::json::parse(experiments::summary_json(run));
  const nlohmann::json& given = j["formation_changes"][0]["setpoints"]["f2"]["offsets"];
  ASSERT_EQ(given.size(), 2u);
  EXPECT_EQ(given[1][1].get<double>(), offsets_of(to_shape, 2)[3]);
  // The resolved file gives the same offsets back, bit for bit.
  const Scenario sc = load_scenario_text(ring_yaml(2.5), "schedule.yaml", experiments::strategies());
  const Scenario again = load_scenario_text(write_scenario_yaml(sc), "resolved.yaml", experiments::strategies());
  const auto& a = sc.teams[0].schedule.at(0).setpoints;
  const auto& b = again.teams[0].schedule.at(0).setpoints;
  ASSERT_EQ(a.size(), static_cast<std::size_t>(4 * kRing));
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].follower, b[k].follower);
    EXPECT_EQ(a[k].constraint, b[k].constraint);
    EXPECT_EQ(a[k].value, b[k].value);
  }
}

TEST(ConsensusSchedule, TheTunerDifferentiatesAConsensusScheduleByCentralDifferences) {
  // The ring's gains k of two followers, tuned over the reshaping run: the
  // scenario has a formation_schedule, so the tuner takes central
  // differences, and its gradient agrees with those of its own cost.
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("lcform_consensus_schedule_tune_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "ring.yaml") << ring_yaml(2.0);
  const std::string text = "name: t\nseed: 3\nhorizon_tail: 0.5\nbackend: {type: ceres, max_iterations: 5, threads: 1}\nparameters:\n"
                           "  - {key: 'formation.followers[f1].law.k', min: 0.2, max: 8}\n"
                           "  - {key: 'formation.followers[f4].law.k', min: 0.2, max: 8}\n"
                           "train: {scenarios: [" + (dir / "ring.yaml").string() + "]}\n"
                           "test: {scenarios: [" + (dir / "ring.yaml").string() + "]}\ncost: {tracking: 1, formation: 1}\n";
  const tuning::TuningSpec spec = tuning::load_tuning_text(text, "t.yaml", dir.string());
  tuning::TuningProblem problem = tuning::build_problem(spec, experiments::strategies());
  fs::remove_all(dir);
  ASSERT_EQ(problem.parameters.size(), 2u);
  const tuning::ParameterBinding& b = problem.train->members()[0].bindings[0];
  EXPECT_NE(b.numeric_reason.find("formation_schedule"), std::string::npos) << b.numeric_reason;
  std::vector<double> x;
  for (const auto& p : problem.parameters) x.push_back(p.initial * 1.05);
  testing::expect_cost_gradient_matches(problem, x, 1e-3, 0.0, /*depends=*/true);
}

/// Amplitude of Laplacian mode m of the error p - p_d, the desired head points in `shape`.
double mode_amplitude(const std::vector<Point>& heads, const std::vector<Point>& shape, int m) {
  std::vector<Point> e(heads.size());
  for (std::size_t i = 0; i < e.size(); ++i) e[i] = {heads[i].x - shape[i].x, heads[i].y - shape[i].y};
  return ring_test::ring_mode_amplitude(e, m);
}

TEST(ConsensusSchedule, AfterTheTransitionEachModeDecaysAtItsLaplacianRate) {
  const double duration = 6.0;
  const auto run = run_text(ring_yaml(duration));
  const FormationChangeEvent e = run.simulator->formation_changes().at(0);
  const double t_end = e.time + e.duration;
  // The followers' head points per step.
  std::map<long long, std::vector<Point>> heads;
  for (const RobotRow& row : run.recorder->robots()) {
    if (row.robot < 1) continue;
    auto& h = heads[std::llround(row.t / kDt)];
    h.resize(kRing);
    const Pose& p = row.frame.pose;
    h[static_cast<std::size_t>(row.robot - 1)] = {p.x + kD * std::cos(p.theta), p.y + kD * std::sin(p.theta)};
  }
  const std::vector<Point> shape = new_shape();
  for (int m = 1; m <= kRing / 2; ++m) {
    const double lambda = 2.0 - 2.0 * std::cos(2.0 * kPi * m / kRing);  // 1, 3, 4
    // Least-squares slope of log(amplitude) from 0.2 s after the transition while the mode is far above round-off.
    const double t0 = t_end + 0.2, t1 = std::min(duration, t_end + 0.2 + 8.0 / (kGain * lambda));
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, a0 = 0.0;
    for (const auto& [step, h] : heads) {
      const double t = static_cast<double>(step) * kDt;
      if (t < t0 || t > t1) continue;
      const double amplitude = mode_amplitude(h, shape, m);
      if (n == 0) a0 = amplitude;
      const double y = std::log(amplitude);
      n += 1;
      sx += t;
      sy += y;
      sxx += t * t;
      sxy += t * y;
    }
    ASSERT_GT(n, 50);
    EXPECT_GT(a0, 1e-4) << "mode " << m << ": the transition's lag leaves an error in it";
    const double rate = -(n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double sampled = -std::log(1.0 - kGain * lambda * kDt) / kDt;
    RecordProperty("rate_mode_" + std::to_string(m), std::to_string(rate));
    EXPECT_NEAR(rate / sampled, 1.0, 5e-3) << "mode " << m << " (lambda " << lambda << "): rate " << rate
                                             << " 1/s, the sampled loop predicts " << sampled;
    EXPECT_NEAR(rate / (kGain * lambda), 1.0, 0.03) << "mode " << m << ": the continuous k lambda";
  }
}

/// A leader on `reference` at 0.2 m/s and two l-psi followers in a wedge,
/// on their set-points; at 2 s r3 leaves its l-psi law to r1 for a
/// consensus law with r2 as its neighbour (the offsets in the leader's frame).
std::string brings_consensus(const std::string& reference) {
  return std::string(R"(name: brings_consensus
simulation: {dt: 0.01, duration: 9, integrator: exact}
world: {target: null}
robot_defaults: {head_offset: 0.05, limits: {v_max: 0.5, accel_max: 2.0}}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
  - {name: r3, pose: setpoints}
leader:
  reference: )") + reference + R"(
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 150}}
    - {robot: r3, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 210}}
formation_schedule:
  - {at: 2, l_rate_max: 0.1, l_accel_max: 0.2,
     followers: [{robot: r3, leaders: [r2], law: {type: consensus, k: 2, frame: leader, offsets: [[0.05, -0.4]]}}]}
)";
}
const std::string kBringsConsensus = brings_consensus("{type: line, speed: 0.2}");

TEST(ConsensusSchedule, ANewConsensusLawMeasuresInItsTeamLeadersFrame) {
  // The leader turns on a circle of 2 m, so r2's heading (the law's first
  // neighbour) differs from the leader's by about 0.13 rad: the start
  // offsets are measured in the leader's frame, as the law's step measures
  // them, so the error is zero at the change (it would be about 4 cm if
  // they were measured in r2's heading).
  const auto run = run_text(brings_consensus("{type: circle, speed: 0.2, radius: 2.0}"));
  const Simulator& sim = *run.simulator;
  ASSERT_EQ(sim.graph_changes().size(), 1u);
  ASSERT_EQ(sim.constraint_labels().size(), sim.start_constraints() + 2);
  for (std::size_t c = sim.start_constraints(); c < sim.constraint_labels().size(); ++c) {
    const auto rows = rows_of(run, c);
    ASSERT_GT(rows.size(), 2u);
    EXPECT_EQ(rows[0].second.setpoint, rows[0].second.value) << "constraint " << c;
    // One step later: at most a step's motion of the formation (0.2 m/s x dt).
    EXPECT_LT(std::abs(rows[1].second.value - rows[1].second.setpoint), 0.2 * 0.01) << "constraint " << c;
  }
}

TEST(ConsensusSchedule, AChangeBringingInAConsensusLawStartsWithZeroError) {
  const auto run = run_text(kBringsConsensus);
  const Simulator& sim = *run.simulator;
  ASSERT_EQ(sim.graph_changes().size(), 1u);
  const FormationChangeEvent e = sim.formation_changes().at(0);
  EXPECT_NEAR(e.time, 2.0, 1e-9);
  // r3's new constraints: dx, dy to r2.
  std::vector<std::size_t> slots;
  const auto& labels = sim.constraint_labels();
  for (std::size_t c = sim.start_constraints(); c < labels.size(); ++c) slots.push_back(c);
  ASSERT_EQ(slots.size(), 2u);
  const double to[2] = {0.05, -0.4};
  std::vector<std::vector<std::pair<double, ConstraintSample>>> rows;
  for (std::size_t q = 0; q < 2; ++q) {
    rows.push_back(rows_of(run, slots[q]));
    EXPECT_EQ(labels[slots[q]].follower, 2);
    EXPECT_EQ(labels[slots[q]].leader, 1);
    EXPECT_EQ(labels[slots[q]].kind, q == 0 ? ConstraintKind::displacement_x : ConstraintKind::displacement_y);
  }
  // What r3 measures to r2 in the leader's frame: r3's head is 2 l sin(30 deg) = 0.3 m to r2's right.
  const double from[2] = {rows[0].front().second.value, rows[1].front().second.value};
  EXPECT_NEAR(from[0], 0.0, 0.01);
  EXPECT_NEAR(from[1], -0.3, 0.01);
  EXPECT_NEAR(e.duration, std::max(transition_time(to[0] - from[0], 0.1, 0.2), transition_time(to[1] - from[1], 0.1, 0.2)), 1e-12);
  for (std::size_t q = 0; q < 2; ++q) {
    ASSERT_NEAR(rows[q].front().first, e.time, 1e-9) << "the new constraint's first row is the change's step";
    // Zero error at the change: the law's offset is what it measures there, exactly.
    EXPECT_EQ(rows[q][0].second.setpoint, rows[q][0].second.value);
    double worst = 0.0;
    for (const auto& [t, sample] : rows[q]) {
      const double s = t - e.time >= e.duration ? 1.0 : transition_fraction((t - e.time) / e.duration);
      worst = std::max(worst, std::abs(sample.setpoint - (from[q] + s * (to[q] - from[q]))));
    }
    EXPECT_LT(worst, 1e-12) << "component " << q;
    EXPECT_EQ(rows[q].back().second.setpoint, to[q]);
  }
  // After the transition r3's error (one neighbour moving straight with the
  // leader, its velocity fed forward) decays as exp(-k t), k = 2 1/s.
  const double t_end = e.time + e.duration;
  std::size_t first = 0;
  while (rows[1][first].first <= t_end) ++first;
  const double e0[2] = {rows[0][first].second.value - to[0], rows[1][first].second.value - to[1]};
  const double n0 = std::hypot(e0[0], e0[1]);
  EXPECT_GT(n0, 1e-3) << "the transition leaves a lag behind it";
  double worst = 0.0;
  for (std::size_t k = first; k < rows[1].size(); ++k) {
    const double decay = std::exp(-2.0 * (rows[1][k].first - rows[1][first].first));
    worst = std::max(worst, std::hypot(rows[0][k].second.value - to[0] - e0[0] * decay, rows[1][k].second.value - to[1] - e0[1] * decay));
  }
  EXPECT_LT(worst / n0, 0.02);
  RecordProperty("decay_deviation", std::to_string(worst / n0));
}

TEST(ConsensusSchedule, ShippedReshapeBecomesALineInTheCorridor) {
  const Scenario sc = load_scenario_file(std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/consensus_reshape.yaml",
                                         experiments::strategies());
  const auto run = experiments::simulate(sc, experiments::strategies());
  EXPECT_EQ(run.summary.status, RunStatus::reached) << run.summary.reason;
  EXPECT_EQ(run.summary.safety.collision_steps, 0);
  const auto& changes = run.simulator->formation_changes();
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(sc.teams[0].schedule[0].trigger, ScheduleTrigger::narrow);
  EXPECT_EQ(sc.teams[0].schedule[1].trigger, ScheduleTrigger::clear);
  EXPECT_NEAR(changes[0].duration, 6.0, 1e-12);  // r5's 0.4 m at 0.1 m/s
  // In the corridor (x from 2.5 to 4.5 m, inner faces at |y| = 0.25 m) every robot is in the line.
  double worst = 0.0;
  for (const RobotRow& row : run.recorder->robots())
    if (row.frame.pose.x > 2.5 && row.frame.pose.x < 4.5) worst = std::max(worst, std::abs(row.frame.pose.y));
  EXPECT_LT(worst, 0.2);
  // The square again at the end, settled.
  for (const ConstraintMetrics& c : run.summary.constraints) {
    ASSERT_TRUE(c.final_error.has_value());
    EXPECT_LT(std::abs(*c.final_error), 1e-3);
  }
}

}  // namespace
}  // namespace lcform
