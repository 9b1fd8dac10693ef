// The consensus formation law (docs/equations.md section 16) in closed loop,
// and the graph check that lets cycles form among laws that need only their
// neighbours' poses.
//
// On a ring of N followers (the cycle graph C_N) with consistent offsets and
// the leader's head-point velocity fed forward, the head points' error
// e = p - p_d (less its mean, which moves with the leader) obeys the sampled
// e_{n+1} = (I - k dt L) e_n: the Laplacian's mode of eigenvalue
// lambda_m = 2 - 2 cos(2 pi m / N) decays at the rate -ln(1 - k lambda_m dt) / dt,
// which is k lambda_m to within k lambda_m dt / 2. Each mode is measured apart
// (its projection on the mode's eigenvectors), so every rate is checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ring_modes.hpp"
#include "lcform/core/scenario_error.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/core/simulator.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

constexpr int kRing = 6;             // followers on the ring
constexpr double kRadius = 0.3;      // [m] of the hexagon of desired head points
constexpr double kD = 0.05;          // [m] head offset
constexpr double kGain = 1.0;        // [1/s]
constexpr double kDt = 0.01;         // [s]

struct Point {
  double x = 0.0, y = 0.0;
};

Point desired(int i) {  // follower i's head point in the formation (world frame), relative to the ring's centre
  const double a = 2.0 * kPi * i / kRing;
  return {kRadius * std::cos(a), kRadius * std::sin(a)};
}

std::string name_of(int i) { return "f" + std::to_string(i); }

/// A leader on a line at 0.2 m/s, 1.5 m ahead, and kRing consensus followers
/// on a ring (each with its two ring neighbours; the leader is no neighbour:
/// its velocity only is fed forward), perturbed by up to `perturbation` [m].
/// `order` lists the followers in the order of `robots:` (a permutation).
std::string ring_yaml(double perturbation, const std::vector<int>& order, const std::string& law_extra = "") {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-perturbation, perturbation);
  std::vector<Point> start(kRing);
  for (int i = 0; i < kRing; ++i) {
    const Point q = desired(i);
    start[static_cast<std::size_t>(i)] = {q.x + u(rng), q.y + u(rng)};
  }
  std::ostringstream s;
  s.precision(17);
  s << "name: ring\nsimulation: {dt: " << kDt << ", duration: 6, integrator: exact}\n"
    << "world: {obstacles: []}\nrobot_defaults: {head_offset: " << kD << ", radius: 0.05}\nrobots:\n"
    << "  - {name: lead, pose: [1.5, 0, 0]}\n";
  for (int i : order) {
    const Point p = start[static_cast<std::size_t>(i)];
    // Heading 0: the centre is d behind the head point.
    s << "  - {name: " << name_of(i) << ", pose: [" << p.x - kD << ", " << p.y << ", 0]}\n";
  }
  s << "leader:\n  reference: {type: line, speed: 0.2}\n  tracking: {type: kanayama}\nformation:\n  followers:\n";
  for (int i = 0; i < kRing; ++i) {
    const int prev = (i + kRing - 1) % kRing, next = (i + 1) % kRing;
    const Point q = desired(i), qp = desired(prev), qn = desired(next);
    s << "    - {robot: " << name_of(i) << ", leaders: [" << name_of(prev) << ", " << name_of(next)
      << "], law: {type: consensus, k: " << kGain << ", offsets: [[" << q.x - qp.x << ", " << q.y - qp.y << "], ["
      << q.x - qn.x << ", " << q.y - qn.y << "]]" << law_extra << "}}\n";
  }
  return s.str();
}

std::vector<int> identity_order() {
  std::vector<int> o(kRing);
  for (int i = 0; i < kRing; ++i) o[static_cast<std::size_t>(i)] = i;
  return o;
}

/// Per step, every follower's head point (indexed by ring position).
struct RingRun {
  std::vector<double> t;
  std::vector<std::vector<Point>> heads;  // [step][ring index]
  std::vector<std::vector<Pose>> poses;   // [step][ring index]
  RunStatus status = RunStatus::running;
};

RingRun run_ring(const std::string& yaml, double duration) {
  const Scenario sc = load_scenario_text(yaml, "ring.yaml", experiments::strategies());
  Simulator sim(sc, experiments::strategies());
  std::vector<std::size_t> robot_of(kRing);
  for (std::size_t r = 0; r < sc.robots.size(); ++r)
    for (int i = 0; i < kRing; ++i)
      if (sc.robots[r].name == name_of(i)) robot_of[static_cast<std::size_t>(i)] = r;
  RingRun run;
  while (sim.status() == RunStatus::running && sim.time() <= duration + 1e-9) {
    sim.compute_commands();
    std::vector<Point> h(kRing);
    std::vector<Pose> p(kRing);
    for (int i = 0; i < kRing; ++i) {
      const Pose q = sim.poses()[robot_of[static_cast<std::size_t>(i)]];
      p[static_cast<std::size_t>(i)] = q;
      h[static_cast<std::size_t>(i)] = {q.x + kD * std::cos(q.theta), q.y + kD * std::sin(q.theta)};
    }
    run.t.push_back(sim.time());
    run.heads.push_back(h);
    run.poses.push_back(p);
    if (sim.status() != RunStatus::running) break;
    sim.integrate();
  }
  run.status = sim.status();
  return run;
}

/// Amplitude of Laplacian mode m (1 .. N/2) of the disagreement e = p - p_d - mean.
double mode_amplitude(const std::vector<Point>& heads, int m) {
  std::vector<Point> e(kRing);
  for (int i = 0; i < kRing; ++i) {
    const Point q = desired(i);
    e[static_cast<std::size_t>(i)] = {heads[static_cast<std::size_t>(i)].x - q.x, heads[static_cast<std::size_t>(i)].y - q.y};
  }
  return ring_test::ring_mode_amplitude(e, m);
}

/// Least-squares slope of log(amplitude) over t in [t0, t1].
double log_slope(const RingRun& run, int m, double t0, double t1) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < run.t.size(); ++k) {
    if (run.t[k] < t0 || run.t[k] > t1) continue;
    const double y = std::log(mode_amplitude(run.heads[k], m));
    n += 1;
    sx += run.t[k];
    sy += y;
    sxx += run.t[k] * run.t[k];
    sxy += run.t[k] * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/// Each mode's measured decay rate [1/s] of a ring run.
std::vector<double> mode_rates(const RingRun& run) {
  std::vector<double> rates;
  for (int m = 1; m <= kRing / 2; ++m) {
    const double lambda = 2.0 - 2.0 * std::cos(2.0 * kPi * m / kRing);  // 1, 3, 4
    // Fit over [0.2 s, t1], t1 where the mode is still far above round-off.
    rates.push_back(-log_slope(run, m, 0.2, std::min(4.0, 8.0 / (kGain * lambda))));
  }
  return rates;
}

TEST(Consensus, RingConvergesAtTheLaplacianRates) {
  // The ring at rest (no feed-forward: its mean stays where it starts), 1 cm
  // off its set-points: each mode at the sampled loop's rate.
  const RingRun run = run_ring(ring_yaml(0.01, identity_order(), ", feedforward: false"), 4.0);
  ASSERT_EQ(run.status, RunStatus::running) << "the run ended early";
  const std::vector<double> rates = mode_rates(run);
  for (int m = 1; m <= kRing / 2; ++m) {
    const double lambda = 2.0 - 2.0 * std::cos(2.0 * kPi * m / kRing);
    const double sampled = -std::log(1.0 - kGain * lambda * kDt) / kDt;
    const double rate = rates[static_cast<std::size_t>(m - 1)];
    RecordProperty("rate_mode_" + std::to_string(m), std::to_string(rate));
    EXPECT_NEAR(rate / sampled, 1.0, 5e-3) << "mode " << m << " (lambda " << lambda << "): rate " << rate
                                             << " 1/s, the sampled loop predicts " << sampled;
    EXPECT_NEAR(rate / (kGain * lambda), 1.0, 0.03) << "mode " << m << ": the continuous k lambda";
  }
}

TEST(Consensus, MovingRingKeepsTheRatesAndMovesWithTheLeader) {
  // With the leader's velocity fed forward the ring moves at 0.2 m/s. The
  // held command's arc at speed v changes each step's head displacement by
  // about v dt / d = 4 %, so the rates hold to within 6 % of k lambda here.
  const RingRun run = run_ring(ring_yaml(0.04, identity_order()), 4.0);
  ASSERT_EQ(run.status, RunStatus::running) << "the run ended early";
  const std::vector<double> rates = mode_rates(run);
  for (int m = 1; m <= kRing / 2; ++m) {
    const double lambda = 2.0 - 2.0 * std::cos(2.0 * kPi * m / kRing);
    EXPECT_NEAR(rates[static_cast<std::size_t>(m - 1)] / (kGain * lambda), 1.0, 0.06) << "mode " << m;
  }
  // The mean moves with the leader (0.2 m/s along x), as the feed-forward says.
  Point m0, m1;
  for (int i = 0; i < kRing; ++i) {
    m0.x += run.heads.front()[static_cast<std::size_t>(i)].x / kRing;
    m1.x += run.heads.back()[static_cast<std::size_t>(i)].x / kRing;
    m0.y += run.heads.front()[static_cast<std::size_t>(i)].y / kRing;
    m1.y += run.heads.back()[static_cast<std::size_t>(i)].y / kRing;
  }
  EXPECT_NEAR((m1.x - m0.x) / (run.t.back() - run.t.front()), 0.2, 2e-3);
  EXPECT_NEAR(m1.y - m0.y, 0.0, 2e-3);
}

TEST(Consensus, ReadsNoCommandOfTheStepSoRobotOrderDoesNotMatter) {
  // The same ring with the followers listed in another order: every law
  // reads the step's snapshot only, so the runs agree bit for bit.
  const RingRun a = run_ring(ring_yaml(0.04, identity_order()), 1.0);
  const RingRun b = run_ring(ring_yaml(0.04, {3, 1, 5, 0, 4, 2}), 1.0);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t k = 0; k < a.poses.size(); ++k)
    for (int i = 0; i < kRing; ++i) {
      const Pose& p = a.poses[k][static_cast<std::size_t>(i)];
      const Pose& q = b.poses[k][static_cast<std::size_t>(i)];
      ASSERT_EQ(p.x, q.x) << "step " << k << ", follower " << i;
      ASSERT_EQ(p.y, q.y);
      ASSERT_EQ(p.theta, q.theta);
    }
}

TEST(Consensus, WithoutFeedForwardTheRingLagsTheLeader) {
  // Without the leader's velocity nothing moves the ring's mean: it stays.
  const RingRun run = run_ring(ring_yaml(0.04, identity_order(), ", feedforward: false"), 1.0);
  double x0 = 0.0, x1 = 0.0;
  for (int i = 0; i < kRing; ++i) {
    x0 += run.heads.front()[static_cast<std::size_t>(i)].x / kRing;
    x1 += run.heads.back()[static_cast<std::size_t>(i)].x / kRing;
  }
  EXPECT_NEAR(x1 - x0, 0.0, 1e-3);
}

/// The first issue of loading `yaml`.
ScenarioIssue first_issue(const std::string& yaml) {
  try {
    load_scenario_text(yaml, "graph.yaml", experiments::strategies());
  } catch (const ScenarioError& e) {
    return e.issues().front();
  }
  ADD_FAILURE() << "loaded:\n" << yaml;
  return {};
}

const char* kThree = R"(name: g
world: {obstacles: []}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: [-0.3, 0.2, 0]}
  - {name: r3, pose: [-0.3, -0.2, 0]}
leader: {reference: {type: line, speed: 0.2}, tracking: {type: kanayama}}
formation:
  followers:
)";

TEST(Consensus, CycleThroughALawThatNeedsCommandsIsRefused) {
  // r2 (consensus) neighbours r1 and r3; r3 (l-psi) follows r2: the cycle
  // r2 -> r3 -> r2 passes a law that needs r2's command of the same step.
  const std::string yaml = std::string(kThree) +
                           "    - {robot: r2, leaders: [r1, r3], law: {type: consensus, offsets: [[-0.3, 0.2], [0, 0.4]]}}\n"
                           "    - {robot: r3, leaders: [r2], law: {type: separation_bearing, l: 0.4, psi_deg: 90}}\n";
  const ScenarioIssue issue = first_issue(yaml);
  EXPECT_EQ(issue.key, "formation.followers[1].leaders");
  EXPECT_EQ(issue.kind, ErrorKind::infeasible);
  EXPECT_NE(issue.reason.find("cycle: 'r3' follows 'r2', 'r2' follows 'r3'"), std::string::npos) << issue.reason;
  EXPECT_NE(issue.reason.find("needs its leaders' commands of the same step"), std::string::npos) << issue.reason;

  // The same cycle entered from the l-psi side (its leader after it).
  const std::string other = std::string(kThree) +
                            "    - {robot: r2, leaders: [r3], law: {type: separation_bearing, l: 0.4, psi_deg: 90}}\n"
                            "    - {robot: r3, leaders: [r1, r2], law: {type: consensus, offsets: [[-0.3, -0.2], [0, -0.4]]}}\n";
  const ScenarioIssue o = first_issue(other);
  EXPECT_EQ(o.key, "formation.followers[0].leaders");
  EXPECT_NE(o.reason.find("'r2' follows 'r3', 'r3' follows 'r2'"), std::string::npos) << o.reason;
  EXPECT_NE(o.reason.find("the law of robot 'r2' ('separation_bearing') needs its leaders' commands"), std::string::npos) << o.reason;
}

TEST(Consensus, CycleAmongConsensusLawsLoads) {
  const std::string yaml = std::string(kThree) +
                           "    - {robot: r2, leaders: [r1, r3], law: {type: consensus, offsets: [[-0.3, 0.2], [0, 0.4]]}}\n"
                           "    - {robot: r3, leaders: [r2], law: {type: consensus, offsets: [[0, -0.4]]}}\n";
  const Scenario sc = load_scenario_text(yaml, "graph.yaml", experiments::strategies());
  ASSERT_EQ(sc.teams.front().followers.size(), 2u);
  EXPECT_EQ(sc.teams.front().followers[0].leaders, (std::vector<int>{0, 2}));
  // The resolved file loads to the same graph.
  const Scenario again = load_scenario_text(write_scenario_yaml(sc), "resolved.yaml", experiments::strategies());
  EXPECT_EQ(again.teams.front().followers[1].leaders, (std::vector<int>{1}));
}

// Offsets no formation meets (around a cycle they do not sum to zero; two
// robots that keep offsets to each other must keep opposite ones): loaded,
// with a warning that names the edge that does not close and by how much.
TEST(Consensus, InconsistentOffsetsAreNamedInAWarning) {
  auto load = [](const std::string& r3_offset) {
    const std::string yaml = std::string(kThree) +
                             "    - {robot: r2, leaders: [r1, r3], law: {type: consensus, offsets: [[-0.3, 0.2], [0, 0.4]]}}\n"
                             "    - {robot: r3, leaders: [r2], law: {type: consensus, offsets: [" + r3_offset + "]}}\n";
    std::vector<ScenarioIssue> warnings;
    LoadOptions o;
    o.warnings = &warnings;
    load_scenario_text(yaml, "graph.yaml", experiments::strategies(), o);
    return warnings;
  };
  EXPECT_TRUE(load("[0, -0.4]").empty());  // r3 - r2 = -(r2 - r3): consistent
  const std::vector<ScenarioIssue> w = load("[0, -0.5]");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].kind, ErrorKind::infeasible);
  EXPECT_EQ(w[0].key, "formation.followers[1].law.offsets");
  EXPECT_NE(w[0].reason.find("inconsistent"), std::string::npos) << w[0].reason;
  EXPECT_NE(w[0].reason.find("misses by 0.1 m"), std::string::npos) << w[0].reason;
  // The shipped cyclic graph is consistent (around each of its cycles the offsets sum to zero).
  std::vector<ScenarioIssue> shipped;
  LoadOptions o;
  o.warnings = &shipped;
  load_scenario_file(std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/consensus.yaml", experiments::strategies(), o);
  EXPECT_TRUE(shipped.empty()) << shipped.front().reason;
}

TEST(Consensus, ShippedScenarioReachesWithoutCollision) {
  // experiments/scenarios/consensus.yaml: four consensus followers on a graph
  // with cycles round the paper's obstacle, with the FCL safety monitor.
  const Scenario sc = load_scenario_file(std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/consensus.yaml",
                                         experiments::strategies());
  const experiments::RunResult run = experiments::simulate(sc, experiments::strategies());
  EXPECT_EQ(run.summary.status, RunStatus::reached) << run.summary.reason;
  EXPECT_EQ(run.summary.safety.collision_steps, 0);
  EXPECT_GT(run.summary.safety.min_robot_clearance, 0.15);  // the square's sides are 0.3 and 0.4 m
  // Every constraint is a consensus displacement, and the formation has settled at the end.
  ASSERT_EQ(run.summary.constraints.size(), 20u);
  for (const ConstraintMetrics& c : run.summary.constraints) {
    EXPECT_TRUE(c.label.kind == ConstraintKind::displacement_x || c.label.kind == ConstraintKind::displacement_y);
    ASSERT_TRUE(c.final_error.has_value());
    EXPECT_LT(std::abs(*c.final_error), 1e-5);
    ASSERT_TRUE(c.max_error.has_value());
    EXPECT_LT(*c.max_error, 0.08);  // the lag in the turn (docs/equations.md section 16.2)
  }
}

}  // namespace
}  // namespace lcform
