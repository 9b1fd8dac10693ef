// String stability as a measured figure (core/include/lcform/core/string_stability.hpp,
// docs/equations.md section 18): which graphs are chain-like; the l-psi
// link's yaw-rate gain against its derivation (the same-step feed-through
// l cos(psi_d) / d at a step of the leader's turn rate, and |H(j Omega)| of
// a sinusoid); summary.json's ratios against the ones computed from
// formation.csv, leader.csv and trajectory.csv; absent figures.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_helpers.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/core/string_stability.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

// A reference that turns the leader at a set rate: it gives the leader's own
// pose as the reference pose, so Kanayama's errors are exactly zero and its
// command is exactly (v_r, omega_r) (docs/equations.md section 2): the
// leader's applied yaw rate is omega(t) itself. omega(t) = 0 before t0;
// after it w0 (a step) or w0 sin(Omega (t - t0)).
class TurnGenerator : public ReferenceGenerator {
 public:
  TurnGenerator(double v, double w0, double omega, double t0) : v_(v), w0_(w0), frequency_(omega), t0_(t0) {}
  GeneratorSpecs specs() const override { return {}; }
  SetupResult setup(const PlanningProblem&) override { return {}; }
  Reference reference(double t, const Pose& leader) override {
    Reference r;
    r.pose = leader;
    r.v = v_;
    // Half a step's margin: t is k dt, so the step lands on the step at t0.
    if (t >= t0_ - 1e-9) r.omega = frequency_ > 0.0 ? w0_ * std::sin(frequency_ * (t - t0_)) : w0_;
    return r;
  }
  void advance(double, double) override {}
  void clear() override {}

 private:
  double v_, w0_, frequency_, t0_;
};

StrategyRegistry with_turn(double w0, double frequency, double t0, double v = 0.2) {
  StrategyRegistry r = experiments::strategies();
  Registry<ReferenceGenerator>::Entry e;
  e.name = "test_turn";
  e.description = "test generator: the leader's own pose, turning at a set rate";
  e.create = [=](const ParamValues&) { return std::make_unique<TurnGenerator>(v, w0, frequency, t0); };
  r.references.add(e);
  return r;
}

/// A chain of n robots, each l straight behind the one before at bearing psi_deg, on set-points.
std::string chain_text(int n, double l, double psi_deg, const std::string& simulation,
                       const std::string& reference = "{type: test_turn}", const std::string& extra = "") {
  std::ostringstream s;
  s << "name: chain\nsimulation: " << simulation << "\nworld: {target: null}\n"
    << "robot_defaults: {radius: 0.02, head_offset: 0.05, wheel_separation: 0.1}\n"
    << "leader:\n  reference: " << reference << "\n  tracking: {type: kanayama}\nrobots:\n"
    << "  - {name: r1, pose: [0, 0, 0]}\n";
  for (int i = 2; i <= n; ++i) s << "  - {name: r" << i << ", pose: setpoints}\n";
  s << "formation:\n  followers:\n";
  for (int i = 2; i <= n; ++i)
    s << "    - {robot: r" << i << ", leaders: [r" << i - 1 << "], law: {type: separation_bearing, l: " << l
      << ", psi_deg: " << psi_deg << "}}\n";
  s << extra;
  return s.str();
}

RunSummary run(const std::string& text, const StrategyRegistry& registry) {
  const Scenario sc = load_scenario_text(text, "chain.yaml", registry);
  return experiments::simulate(sc, registry).summary;
}

const StringStabilityTeam& only_team(const RunSummary& s) {
  EXPECT_EQ(s.string_stability.size(), 1u);
  return s.string_stability.front();
}

// --- Which graphs are chain-like -------------------------------------------

TEST(StringStability, ChainTreeAndTheGraphsThatAreNeither) {
  const StrategyRegistry& reg = experiments::strategies();
  const std::string paper = std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml";
  // The seed's graph: r3 keeps l-l to r1 and r2.
  const Scenario seed = load_scenario_file(paper, reg);
  const ChainStructure s = chain_structure(seed, 0);
  EXPECT_FALSE(s.chain_like);
  EXPECT_NE(s.reason.find("'r3' keeps its formation to 2 robots ('r1', 'r2')"), std::string::npos) << s.reason;
  // SB12C_SB13C: r2 and r3 both keep l-psi to r1: a tree of depth 1.
  LoadOptions o;
  o.overrides = {parse_override("formation={preset: SB12C_SB13C, l12: 0.2, psi12_deg: 260, l13: 0.2, psi13_deg: 100}")};
  const ChainStructure tree = chain_structure(load_scenario_file(paper, reg, o), 0);
  EXPECT_TRUE(tree.chain_like);
  EXPECT_TRUE(tree.branched);
  EXPECT_EQ(tree.predecessor, (std::vector<int>{-1, 0, 0}));
  EXPECT_EQ(tree.depth, (std::vector<int>{0, 1, 1}));
  // SB12C_SB23C: r1 <- r2 <- r3, a chain.
  o.overrides = {parse_override("formation={preset: SB12C_SB23C, l12: 0.2, psi12_deg: 180, l23: 0.2, psi23_deg: 180}")};
  const ChainStructure chain = chain_structure(load_scenario_file(paper, reg, o), 0);
  EXPECT_TRUE(chain.chain_like);
  EXPECT_FALSE(chain.branched);
  EXPECT_EQ(chain.predecessor, (std::vector<int>{-1, 0, 1}));
  EXPECT_EQ(chain.depth, (std::vector<int>{0, 1, 2}));
  // Consensus with one neighbour each: chain-like when the neighbours lead
  // back to the leader (r4 -> r2 -> r1 with r3 -> r4: depths 0, 1, 3, 2), not
  // when two followers keep to each other.
  const std::string consensus = R"(name: c
world: {target: [5, 0]}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: [-0.3, 0, 0]}
  - {name: r3, pose: [-0.9, 0, 0]}
  - {name: r4, pose: [-0.6, 0, 0]}
leader: {reference: {type: line}, tracking: {type: kanayama}}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: consensus, offsets: [[-0.3, 0]]}}
    - {robot: r3, leaders: [r4], law: {type: consensus, offsets: [[-0.3, 0]]}}
    - {robot: r4, leaders: [r2], law: {type: consensus, offsets: [[-0.3, 0]]}}
)";
  const ChainStructure c = chain_structure(load_scenario_text(consensus, "c.yaml", reg), 0);
  EXPECT_TRUE(c.chain_like) << c.reason;
  EXPECT_EQ(c.predecessor, (std::vector<int>{-1, 0, 3, 1}));
  EXPECT_EQ(c.depth, (std::vector<int>{0, 1, 3, 2}));
  std::string cycle = consensus;
  cycle.replace(cycle.find("leaders: [r2]"), 13, "leaders: [r3]");
  const ChainStructure none = chain_structure(load_scenario_text(cycle, "c.yaml", reg), 0);
  EXPECT_FALSE(none.chain_like);
  EXPECT_NE(none.reason.find("'r3' does not lead back to the team's leader 'r1'"), std::string::npos) << none.reason;
}

TEST(StringStability, TheSeedsGraphGetsAnEntryWithItsReasonAndNoFigures) {
  const StrategyRegistry& reg = experiments::strategies();
  const Scenario sc = load_scenario_file(std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml", reg);
  const experiments::RunResult run = experiments::simulate(sc, reg);
  const StringStabilityTeam& t = only_team(run.summary);
  EXPECT_FALSE(t.chain_like);
  EXPECT_TRUE(t.robots.empty());
  const nlohmann::json j = nlohmann::json::parse(experiments::summary_json(run))["string_stability"];
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["team"], "team1");
  EXPECT_EQ(j[0]["chain_like"], false);
  EXPECT_TRUE(j[0]["graph"].is_null());
  EXPECT_NE(j[0]["reason"].get<std::string>().find("'r3' keeps its formation to 2 robots"), std::string::npos);
  EXPECT_TRUE(j[0]["robots"].empty());
  EXPECT_TRUE(j[0]["error_ratio"].is_null());
  EXPECT_TRUE(j[0]["yaw_rate_ratio"].is_null());
  // Nothing printed for it.
  EXPECT_EQ(run.summary.brief_report(sc).find("string stability"), std::string::npos);
}

// --- The l-psi link's yaw-rate gain (docs/equations.md section 18.2) -----------

// A step of the leader's turn rate w0 at t0, the chain straight and on its
// set-points before it: in the same step each follower's law gives
// omega_j = (l cos(psi_d) / d) omega_i exactly (every error and the relative
// heading are zero there), and in the linear regime the step response of
// H(s) = (v + l cos(psi_d) s) / (v + d s) peaks there when |l cos psi_d| > d.
// So every link's peak ratio is |l cos psi_d| / d, at t0, to rounding
// (measured: within 1e-13; the test allows 1e-9).
TEST(StringStability, AStepOfTheLeadersTurnRateIsAmplifiedByLOverDPerLink) {
  const double w0 = 0.005, t0 = 1.0, l = 0.2, d = 0.05;
  for (const double psi_deg : {180.0, 150.0}) {
    SCOPED_TRACE(psi_deg);
    const RunSummary s = run(chain_text(4, l, psi_deg, "{dt: 0.01, duration: 6, string_stability_from: 0.5}"),
                             with_turn(w0, 0.0, t0));
    const StringStabilityTeam& t = only_team(s);
    ASSERT_TRUE(t.chain_like);
    ASSERT_EQ(t.robots.size(), 4u);
    const double gain = std::abs(l * std::cos(deg_to_rad(psi_deg))) / d;  // 4 and 3.464
    EXPECT_NEAR(*t.robots[0].peak_yaw_rate, w0, 1e-15);
    for (std::size_t k = 1; k < 4; ++k) {
      SCOPED_TRACE(k);
      EXPECT_NEAR(*t.robots[k].yaw_rate_ratio, gain, 1e-9 * gain);
      EXPECT_NEAR(*t.robots[k].peak_yaw_rate_time, t0, 1e-9);
      EXPECT_NEAR(*t.robots[k].peak_yaw_rate, w0 * std::pow(gain, static_cast<double>(k)), 1e-9);
    }
    EXPECT_NEAR(*t.yaw_rate_ratio.geometric_mean, gain, 1e-9 * gain);
    EXPECT_EQ(t.yaw_rate_ratio.links, 3);
  }
}

// |l cos psi_d| <= d: |H(j Omega)| <= 1 at every frequency and the step
// response rises monotonically from l cos(psi_d) / d to 1 (section 18.2):
// the link does not amplify; the peak is the steady turn's w0 (the
// formation turns as a rigid body), approached from below: within 1e-6
// after 10 s = 40 d / v (measured: 2e-9).
TEST(StringStability, ALinkWithLCosPsiBelowDDoesNotAmplify) {
  const double w0 = 0.005;
  const RunSummary s = run(chain_text(4, 0.2, 260.0, "{dt: 0.01, duration: 11, string_stability_from: 0.5}"),
                           with_turn(w0, 0.0, 1.0));
  const StringStabilityTeam& t = only_team(s);
  for (std::size_t k = 1; k < 4; ++k) {
    SCOPED_TRACE(k);
    EXPECT_NEAR(*t.robots[k].yaw_rate_ratio, 1.0, 1e-6);
    EXPECT_NEAR(*t.robots[k].peak_yaw_rate, w0, 1e-6 * w0);
  }
}

// A sinusoid of the leader's turn rate, w0 sin(Omega t): in the steady state
// each link multiplies its amplitude by |H(j Omega)| =
// sqrt((v^2 + l^2 Omega^2) / (v^2 + d^2 Omega^2)), which is exactly 2 for
// v = l = 0.2, d = 0.05, Omega = 2 rad/s (and 4 at Omega -> infinity). The
// peaks are taken after 5 s = 20 d / v, when the transient is below 1e-8 of
// it. The sampled loop deviates by O(dt) (each command is held over dt):
// measured 1.9e-3 at dt = 0.01 s (0.1 %) and 9.9e-4 at 0.005 s. The test
// allows 0.25 % and asks the deviation to halve with dt (within 10 %).
TEST(StringStability, ASinusoidIsAmplifiedByTheLinksFrequencyResponse) {
  const double w0 = 0.002, frequency = 2.0, v = 0.2, l = 0.2, d = 0.05;
  const double gain = std::sqrt((v * v + l * l * frequency * frequency) / (v * v + d * d * frequency * frequency));
  ASSERT_NEAR(gain, 2.0, 1e-15);
  double deviation[2] = {0.0, 0.0};
  for (int half = 0; half < 2; ++half) {
    const double dt = half == 0 ? 0.01 : 0.005;
    const RunSummary s = run(chain_text(4, l, 180.0, "{dt: " + std::to_string(dt) + ", duration: 12, string_stability_from: 6}"),
                             with_turn(w0, frequency, 1.0, v));
    const StringStabilityTeam& t = only_team(s);
    for (std::size_t k = 1; k < 4; ++k) {
      SCOPED_TRACE(k);
      EXPECT_NEAR(*t.robots[k].yaw_rate_ratio, gain, 2.5e-3 * gain);
      deviation[half] = std::max(deviation[half], std::abs(*t.robots[k].yaw_rate_ratio - gain));
    }
  }
  EXPECT_NEAR(deviation[1] / deviation[0], 0.5, 0.05) << deviation[0] << " " << deviation[1];
}

// --- Absent figures -----------------------------------------------------------

// A leader that goes exactly straight has a zero peak error and yaw rate: its
// follower's ratios are absent (not 0, not infinite), and the geometric mean
// is over the other links only.
TEST(StringStability, AZeroPeakGivesNoRatio) {
  const RunSummary s = run(chain_text(3, 0.2, 180.0, "{dt: 0.01, duration: 3, string_stability_from: 0}"),
                           with_turn(0.0, 0.0, 1.0));
  const StringStabilityTeam& t = only_team(s);
  EXPECT_EQ(*t.robots[0].peak_error, 0.0);
  EXPECT_EQ(*t.robots[0].peak_yaw_rate, 0.0);
  EXPECT_FALSE(t.robots[0].error_ratio);  // the leader has no predecessor
  EXPECT_FALSE(t.robots[1].error_ratio);
  EXPECT_FALSE(t.robots[1].yaw_rate_ratio);
  EXPECT_LE(t.yaw_rate_ratio.links, 1);
}

// The largest ratio with its link; the geometric mean over the positive
// ratios (a zero would make it 0 whatever the others are); absent ones skipped.
TEST(StringStability, RatioSummaryOfAbsentZeroAndPositiveRatios) {
  const RatioSummary r = summarise_ratios({2.0, std::nullopt, 0.0, 8.0}, {5, 6, 7, 8});
  EXPECT_EQ(*r.max, 8.0);
  EXPECT_EQ(r.max_robot, 8);
  EXPECT_EQ(r.links, 3);
  EXPECT_EQ(r.geometric_mean_links, 2);
  EXPECT_NEAR(*r.geometric_mean, 4.0, 1e-15);
  const RatioSummary none = summarise_ratios({std::nullopt}, {5});
  EXPECT_FALSE(none.max);
  EXPECT_FALSE(none.geometric_mean);
  EXPECT_EQ(none.links, 0);
}

// No frame in the window (the leader reaches its target at 1.25 s, before
// the window opens at 2.5 s): every peak and ratio absent.
TEST(StringStability, ARunThatEndsBeforeTheWindowMeasuresNothing) {
  std::string text = chain_text(3, 0.2, 180.0, "{dt: 0.01, duration: 3, string_stability_from: 2.5}");
  text.replace(text.find("{target: null}"), 14, "{target: [0.3, 0.0]}");
  const RunSummary s = run(text, with_turn(0.0, 0.0, 0.5));
  ASSERT_EQ(s.status, RunStatus::reached);
  ASSERT_LT(s.end_time, 2.5);
  const StringStabilityTeam& t = only_team(s);
  ASSERT_TRUE(t.chain_like);
  for (const StringStabilityRobot& r : t.robots) {
    EXPECT_FALSE(r.peak_error);
    EXPECT_FALSE(r.peak_yaw_rate);
    EXPECT_FALSE(r.yaw_rate_ratio);
  }
  EXPECT_FALSE(t.yaw_rate_ratio.max);
  EXPECT_FALSE(t.yaw_rate_ratio.geometric_mean);
  EXPECT_EQ(t.yaw_rate_ratio.links, 0);
}

// A follower that drops out ends its figures, and so does the follower
// that falls back because of it (their place in the graph is gone).
TEST(StringStability, ADropoutEndsTheFiguresOfTheRobotsItRewires) {
  const std::string text =
      chain_text(3, 0.2, 180.0, "{dt: 0.01, duration: 4, string_stability_from: 0}", "{type: test_turn}",
                 "faults:\n  dropouts:\n    - {robot: r2, time: 2.0, mode: leave}\n");
  const RunSummary s = run(text, with_turn(0.01, 0.0, 1.0));
  const StringStabilityTeam& t = only_team(s);
  EXPECT_FALSE(t.robots[0].ended);
  ASSERT_TRUE(t.robots[1].ended);
  EXPECT_NEAR(*t.robots[1].ended, 2.0, 1e-9);
  ASSERT_TRUE(t.robots[2].ended);
  EXPECT_NEAR(*t.robots[2].ended, 2.0, 1e-9);
  // Measured before: the step at 1 s, amplified by l / d = 4 per link.
  EXPECT_NEAR(*t.robots[2].yaw_rate_ratio, 4.0, 1e-9);
}

// --- The window's key -----------------------------------------------------------

TEST(StringStability, TheWindowDefaultsToTheSettlingTimeAndRoundTrips) {
  const StrategyRegistry reg = with_turn(0.01, 0.0, 1.0);
  const Scenario defaults = load_scenario_text(chain_text(2, 0.2, 180.0, "{dt: 0.01, settling_time: 1.5}"), "d.yaml", reg);
  EXPECT_FALSE(defaults.simulation.string_stability_from);
  EXPECT_EQ(defaults.simulation.string_stability_start(), 1.5);
  const std::string resolved = write_scenario_yaml(defaults);
  EXPECT_NE(resolved.find("string_stability_from: 1.5"), std::string::npos);
  const Scenario again = load_scenario_text(resolved, "scenario.resolved.yaml", reg);
  EXPECT_EQ(again.simulation.string_stability_start(), 1.5);
  EXPECT_EQ(write_scenario_yaml(again), resolved);
  const Scenario set = load_scenario_text(chain_text(2, 0.2, 180.0, "{dt: 0.01, string_stability_from: 0}"), "s.yaml", reg);
  EXPECT_EQ(set.simulation.string_stability_start(), 0.0);
}

// --- Two paths that must agree: summary.json and the CSV files ----------------

std::vector<std::map<std::string, std::string>> read_csv(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) header.push_back(cell);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::map<std::string, std::string> row;
    std::size_t i = 0;
    for (std::string cell; std::getline(ls, cell, ',') && i < header.size(); ++i) row[header[i]] = cell;
    rows.push_back(row);
  }
  return rows;
}

double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// Two teams: an l-psi chain from a perturbed start behind a waypoint corner,
// and a consensus chain (one neighbour each, dx and dy) on the same path.
// The peaks and ratios recomputed from formation.csv (sqrt(e_l^2 + (l_d
// e_psi)^2), sqrt(e_dx^2 + e_dy^2)), leader.csv (hypot(e1, e2)) and
// trajectory.csv (|omega|) over t >= from agree with summary.json to the
// CSV files' 12 digits.
TEST(StringStability, SummaryAgreesWithTheRecordedFiles) {
  using namespace lcform::test;
  const fs::path box = sandbox("string_stability");
  {
    std::ofstream f(box / "two_chains.yaml");
    f << R"(name: two_chains
simulation: {dt: 0.01, duration: 8, settling_time: 1.0}
world: {obstacles: []}
robot_defaults: {radius: 0.02, head_offset: 0.05, wheel_separation: 0.1}
leader:
  reference: {type: waypoints, points: [[1.0, 0.0], [2.0, 1.0]], turn_radius: 0.5, speed: 0.2}
  tracking: {type: kanayama}
teams:
  - name: lpsi
    target: null
    robots:
      - {name: a1, pose: [0, 0, 0]}
      - {name: a2, pose: [-0.27, 0.02, 0.05]}
      - {name: a3, pose: [-0.5, -0.01, -0.04]}
      - {name: a4, pose: [-0.76, 0.03, 0.0]}
    formation:
      followers:
        - {robot: a2, leaders: [a1], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
        - {robot: a3, leaders: [a2], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
        - {robot: a4, leaders: [a3], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
  - name: consensus
    target: null
    robots:
      - {name: c1, pose: [0, -2, 0]}
      - {name: c2, pose: [-0.32, -1.98, 0]}
      - {name: c3, pose: [-0.58, -2.03, 0]}
    formation:
      followers:
        - {robot: c2, leaders: [c1], law: {type: consensus, k: 2, frame: leader, offsets: [[-0.3, 0]]}}
        - {robot: c3, leaders: [c2], law: {type: consensus, k: 2, frame: leader, offsets: [[-0.3, 0]]}}
)";
  }
  const CommandResult r = run_lcform("run two_chains.yaml --out run --no-plots", box);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("string stability of team lpsi (chain of 4 robots, from 1.0 s): yaw-rate ratio max"),
            std::string::npos) << r.out;
  const nlohmann::json summary = nlohmann::json::parse(read_text(box / "run" / "summary.json"));
  const nlohmann::json& entries = summary["string_stability"];
  ASSERT_EQ(entries.size(), 2u);
  const double from = 1.0;

  // Per robot name: the peak error, from the CSV files.
  std::map<std::string, double> peak_error, peak_yaw;
  std::map<std::string, std::string> team_leader = {{"lpsi", "a1"}, {"consensus", "c1"}};
  for (const auto& row : read_csv(box / "run" / "leader.csv")) {
    if (std::stod(row.at("t")) < from) continue;
    const std::string& leader = team_leader.at(row.at("team"));
    const double e = std::hypot(std::stod(row.at("e1")), std::stod(row.at("e2")));
    peak_error[leader] = std::max(peak_error[leader], e);
  }
  // formation.csv: per (t, follower) the squared errors, bearings at l_d.
  std::map<std::pair<std::string, std::string>, double> sum_sq, l_setpoint, psi_error;
  for (const auto& row : read_csv(box / "run" / "formation.csv")) {
    if (std::stod(row.at("t")) < from) continue;
    const auto key = std::make_pair(row.at("t"), row.at("follower"));
    const double e = std::stod(row.at("value")) - std::stod(row.at("setpoint"));
    const std::string& kind = row.at("kind");
    if (kind == "l") l_setpoint[key] = std::stod(row.at("setpoint"));
    if (kind == "psi") psi_error[key] = wrap_angle(e);
    else sum_sq[key] += e * e;
  }
  for (const auto& [key, e] : psi_error) sum_sq[key] += (l_setpoint.at(key) * e) * (l_setpoint.at(key) * e);
  for (const auto& [key, ss] : sum_sq) peak_error[key.second] = std::max(peak_error[key.second], std::sqrt(ss));
  for (const auto& row : read_csv(box / "run" / "trajectory.csv")) {
    if (std::stod(row.at("t")) < from) continue;
    peak_yaw[row.at("robot")] = std::max(peak_yaw[row.at("robot")], std::abs(std::stod(row.at("omega"))));
  }

  int checked = 0;
  for (const nlohmann::json& team : entries) {
    SCOPED_TRACE(team["team"].get<std::string>());
    ASSERT_TRUE(team["chain_like"].get<bool>());
    EXPECT_EQ(team["graph"], "chain");
    EXPECT_EQ(team["from"].get<double>(), from);
    double log_sum = 0.0, largest = 0.0;
    int links = 0;
    for (const nlohmann::json& robot : team["robots"]) {
      const std::string name = robot["robot"];
      SCOPED_TRACE(name);
      EXPECT_LT(relative(robot["peak_error"].get<double>(), peak_error.at(name)), 1e-9);
      EXPECT_LT(relative(robot["peak_yaw_rate"].get<double>(), peak_yaw.at(name)), 1e-9);
      if (robot["predecessor"].is_null()) {
        EXPECT_EQ(robot["error"], "tracking_position");
        EXPECT_TRUE(robot["error_ratio"].is_null());
        continue;
      }
      const std::string predecessor = robot["predecessor"];
      const double error_ratio = peak_error.at(name) / peak_error.at(predecessor);
      EXPECT_LT(relative(robot["error_ratio"].get<double>(), error_ratio), 1e-9);
      EXPECT_LT(relative(robot["yaw_rate_ratio"].get<double>(), peak_yaw.at(name) / peak_yaw.at(predecessor)), 1e-9);
      log_sum += std::log(error_ratio);
      largest = std::max(largest, error_ratio);
      ++links;
      ++checked;
    }
    EXPECT_EQ(team["error_ratio"]["links"].get<int>(), links);
    EXPECT_EQ(team["error_ratio"]["geometric_mean_links"].get<int>(), links);
    EXPECT_LT(relative(team["error_ratio"]["geometric_mean"].get<double>(), std::exp(log_sum / links)), 1e-9);
    EXPECT_LT(relative(team["error_ratio"]["max"].get<double>(), largest), 1e-9);
  }
  EXPECT_EQ(checked, 5);
}

}  // namespace
}  // namespace lcform
