// The tuner evaluates a scenario by running the simulator itself
// (BasicSimulator<double> for values, BasicSimulator<Jet> for derivatives):
// the Jet run has the double run's values; the exact gradient of the cost
// matches central differences, also through faults in the loop and for a
// templated law registered here, in the test, with no edit to lcform_tuning;
// every evaluation replays with `lcform run` of its resolved file (same
// trajectory hash); the normalised cost gives each term its weight at the
// initial values; keys address followers by name and may share one value;
// multi_start is seeded, and --jobs changes nothing but the time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "lcform/testing/plugin_checks.hpp"
#include "lcform/controllers/formation_laws.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/core/simulator.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/tuning/tuner.hpp"

namespace lcform::tuning {
namespace {

namespace fs = std::filesystem;

const std::string kTuningDir = std::string(LCFORM_SOURCE_DIR) + "/experiments/tuning";

/// Three robots, the graph written out (so followers are addressed by name),
/// robot 2 started off its set-points and the leader off the reference's
/// heading, so every gain acts from the start. `faults` goes under faults:.
std::string graph_scenario(const std::string& law2 = "separation_bearing", const std::string& faults = "") {
  std::string s =
      "name: graph\nseed: 4\nsimulation: {dt: 0.01, duration: 8}\n"
      "world: {target: [1.6, 0.1], arrival_radius: 0.02, obstacles: [{type: circle, center: [0.8, -0.35], radius: 0.15}]}\n"
      "robot_defaults: {limits: {wheel_speed_max: 0.35}}\n"
      "robots:\n  - {name: lead, pose_deg: [0, 0, 20]}\n  - {name: r2, pose: [-0.32, 0.12, 0.25]}\n"
      "  - {name: r3, pose: setpoints}\n"
      "leader:\n  reference: {type: limit_cycle, r_v: 0.45, speed: 0.2}\n  tracking: {type: kanayama}\n"
      "formation:\n  followers:\n"
      "    - {robot: r2, leaders: [lead], law: {type: " + law2 + ", l: 0.3, psi_deg: 220}}\n"
      "    - {robot: r3, leaders: [lead, r2], law: {type: separation_separation, l_a: 0.3, l_b: 0.3}}\n";
  if (!faults.empty()) s += "faults: " + faults + "\n";
  return s;
}

fs::path write_temp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("lcform_tuning_sim_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

/// A tuning file over one training scenario file (and one test file).
std::string tuning_text(const fs::path& scenario, const std::string& parameters, const std::string& cost,
                        const std::string& extra = "") {
  return "name: t\nseed: 3\nhorizon_tail: 0.5\n" + extra +
         "backend: {type: ceres, max_iterations: 5, threads: 1}\nparameters:\n" + parameters +
         "train: {scenarios: [" + scenario.string() + "]}\ntest: {scenarios: [" + scenario.string() + "]}\ncost: " + cost + "\n";
}

TuningProblem problem_of(const std::string& text, const StrategyRegistry& registry = experiments::strategies()) {
  const TuningSpec spec = load_tuning_text(text, "t.yaml", kTuningDir);
  return build_problem(spec, registry);
}

const std::string kSevenGains =
    "  - {key: leader.tracking.k1, min: 0.5, max: 8}\n"
    "  - {key: leader.tracking.k2, min: 5, max: 80}\n"
    "  - {key: leader.tracking.k3, min: 2, max: 30}\n"
    "  - {key: 'formation.followers[r2].law.k_l', min: 0.5, max: 8}\n"
    "  - {key: 'formation.followers[r2].law.k_psi', min: 0.5, max: 8}\n"
    "  - {key: 'formation.followers[r3].law.k_a', min: 0.5, max: 8}\n"
    "  - {key: 'formation.followers[r3].law.k_b', min: 0.5, max: 8}\n";

// Every term on, the barrier active from the start (safety distance 0.6 m).
const std::string kEveryTerm =
    "{tracking: 1, formation: 1, effort: 0.1, limit_violation: 1, clearance_barrier: 1, safety_distance: 0.6, "
    "time_to_target: 0.1, scales: {limit_violation: 1.0e-4}}";

/// The gradient of the set's cost, 2 J^T r, against central differences of the cost, off the file's values.
void expect_gradient_matches(TuningProblem& problem, double tolerance) {
  std::vector<double> x;
  for (const TunedParameter& p : problem.parameters) x.push_back(p.initial * 1.05);
  testing::expect_cost_gradient_matches(problem, x, tolerance, 1e-3);
}

TEST(TuningSimulator, JetRunHasTheValuesOfTheDoubleRun) {
  const StrategyRegistry& reg = experiments::strategies();
  const Scenario s = load_scenario_text(graph_scenario(), "graph.yaml", reg);
  ASSERT_EQ(jet_blocker(s, reg), "");
  Simulator a(s, reg);
  BasicSimulator<Jet> b(s, reg);
  double worst = 0.0;
  int steps = 0;
  while (a.status() == RunStatus::running && b.status() == RunStatus::running) {
    a.step();
    b.step();
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      worst = std::max({worst, std::abs(a.poses()[i].x - b.poses()[i].x.a), std::abs(a.poses()[i].y - b.poses()[i].y.a),
                        std::abs(wrap_angle(a.poses()[i].theta - b.poses()[i].theta.a))});
    }
    ++steps;
  }
  EXPECT_GT(steps, 700);
  EXPECT_EQ(a.status(), b.status());
  // The same step on both scalars; only wrap_angle's double fast path differs in the last bits.
  EXPECT_LE(worst, 1e-12) << "over " << steps << " steps";
}

TEST(TuningSimulator, ExactGradientMatchesCentralDifferences) {
  TuningProblem problem = problem_of(tuning_text(write_temp("graph.yaml", graph_scenario()), kSevenGains, kEveryTerm));
  for (const TunedParameter& p : problem.parameters) EXPECT_TRUE(p.automatic) << p.spec.name();
  expect_gradient_matches(problem, 1e-5);
}

TEST(TuningSimulator, ExactGradientThroughFaultsInTheLoop) {
  // Noise, a slow camera with latency, late commands, late wheels: every fault
  // acts as in a run, and the derivative flows through their arithmetic.
  const std::string faults =
      "{sensing: {pose_noise_std: [0.002, 0.002, 0.008], rate: 50, latency: 0.03}, communication: {latency: 0.02}, "
      "actuation: {delay: 0.02}}";
  TuningProblem problem =
      problem_of(tuning_text(write_temp("faulted.yaml", graph_scenario("separation_bearing", faults)), kSevenGains,
                             "{tracking: 1, formation: 1, effort: 0.1}"));
  for (const TunedParameter& p : problem.parameters) EXPECT_TRUE(p.automatic) << p.spec.name();
  // Common random numbers: the same noise at every evaluation.
  std::vector<double> x0;
  for (const TunedParameter& p : problem.parameters) x0.push_back(p.initial);
  EXPECT_EQ(problem.train->evaluate(x0.data(), false).cost, problem.train->evaluate(x0.data(), false).cost);
  expect_gradient_matches(problem, 1e-5);
}

// A formation law written on the scalar template, here in the test: the l-psi
// law with one gain k for both errors. Registered beside the built-ins, it
// gets exact derivatives with no edit to lcform_tuning.
template <class T>
class OneGainBearingLaw final : public FormationController_<T> {
 public:
  struct Options {
    T l = T(0.2);
    T psi = T(kPi);
    T k = T(2.0);
  };
  static const ParamTable<Options>& param_table() {
    static const ParamTable<Options> table = [] {
      ParamTable<Options> t;
      t.tunable("l", &Options::l, "m", "distance set-point", Range::positive(), kRoleDistanceSetpoint)
          .tunable_degrees("psi_deg", &Options::psi, "bearing set-point", Range::closed(-360, 360), kRoleBearingSetpoint)
          .tunable("k", &Options::k, "1/s", "decay rate of both errors", Range::positive(), kRoleDecayRate);
      return t;
    }();
    return table;
  }
  explicit OneGainBearingLaw(Options o) : law_{o.l, o.psi, o.k, o.k, {}} {}
  int num_leaders() const override { return 1; }
  int num_constraints() const override { return 2; }
  ConstraintInfo constraint(int i) const override {
    return i == 1 ? ConstraintInfo{ConstraintKind::bearing, 0} : ConstraintInfo{ConstraintKind::distance, 0};
  }
  void setup(const FollowerGeometry& g) override { d_ = T(g.head_offset); }
  FormationOutput_<T> command(const Pose_<T>& self, std::span<const LeaderState_<T>> leaders,
                              std::span<ConstraintSample_<T>> samples) override {
    const auto r = controllers::separation_bearing_command(leaders[0].pose, leaders[0].applied, self, d_, law_);
    samples[0] = {r.outputs.l, law_.l_d};
    samples[1] = {r.outputs.psi, wrap_angle(law_.psi_d)};
    return {r.command, r.singular};
  }
  std::optional<Pose> place_on_setpoints(std::span<const Pose>, double, bool) const override { return std::nullopt; }

 private:
  controllers::SeparationBearingLaw_<T> law_;
  T d_ = T(0.05);
};

TEST(TuningSimulator, ATemplatedLawRegisteredInTheTestGetsExactDerivatives) {
  StrategyRegistry reg = experiments::strategies();
  ASSERT_TRUE(reg.formations.add_templated<OneGainBearingLaw>("one_gain_bearing", "l-psi with one gain (test)"));
  const std::string params = "  - {key: 'formation.followers[r2].law.k', min: 0.5, max: 8}\n"
                             "  - {key: leader.tracking.k1, min: 0.5, max: 8}\n";
  TuningProblem problem =
      problem_of(tuning_text(write_temp("one_gain.yaml", graph_scenario("one_gain_bearing")), params,
                             "{tracking: 1, formation: 1}"),
                 reg);
  ASSERT_TRUE(problem.parameters[0].automatic);
  expect_gradient_matches(problem, 1e-5);

  // The same law as a double-only class: central differences, and the report says why.
  StrategyRegistry plain = experiments::strategies();
  ASSERT_TRUE(plain.formations.add<OneGainBearingLaw<double>>("one_gain_bearing", "double only (test)"));
  TuningProblem numeric =
      problem_of(tuning_text(write_temp("one_gain.yaml", graph_scenario("one_gain_bearing")), params,
                             "{tracking: 1, formation: 1}"),
                 plain);
  EXPECT_FALSE(numeric.parameters[0].automatic);
  EXPECT_FALSE(numeric.parameters[1].automatic);  // the whole scenario runs on values
  const ParameterBinding& b = numeric.train->members()[0].bindings[0];
  EXPECT_NE(b.numeric_reason.find("one_gain_bearing"), std::string::npos) << b.numeric_reason;
  expect_gradient_matches(numeric, 1e-4);
}

TEST(TuningSimulator, EveryEvaluationReplaysWithLcformRun) {
  const StrategyRegistry& reg = experiments::strategies();
  // The paper (a preset), a faulted scenario, and a 5-robot graph.
  const std::string paper = std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml";
  const std::string five =
      "name: five\nsimulation: {dt: 0.01, duration: 20}\nworld: {target: [3, 0]}\n"
      "robots:\n  - {name: a, pose: [0, 0, 0]}\n  - {name: b, pose: setpoints}\n  - {name: c, pose: setpoints}\n"
      "  - {name: d, pose: setpoints}\n  - {name: e, pose: setpoints, mirror: true}\n"
      "leader: {reference: {type: limit_cycle, speed: 0.2}, tracking: {type: kanayama}}\n"
      "formation:\n  followers:\n"
      "    - {robot: b, leaders: [a], law: {type: separation_bearing, l: 0.3, psi_deg: 225}}\n"
      "    - {robot: c, leaders: [a], law: {type: separation_bearing, l: 0.3, psi_deg: 135}}\n"
      "    - {robot: d, leaders: [b], law: {type: separation_bearing, l: 0.3, psi_deg: 200}}\n"
      "    - {robot: e, leaders: [a, c], law: {type: separation_separation, l_a: 0.5, l_b: 0.3}}\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {paper, "  - {key: formation.k_l, min: 0.5, max: 8}\n"},
      {write_temp("faulted.yaml", graph_scenario("separation_bearing",
                                                 "{sensing: {pose_noise_std: [0.002, 0.002, 0.008], rate: 20}, "
                                                 "dropouts: [{robot: r2, time: 3}]}"))
           .string(),
       "  - {key: 'formation.followers[r3].law.k_a', min: 0.5, max: 8}\n"},
      {write_temp("five.yaml", five).string(), "  - {key: 'formation.followers[d].law.k_psi', min: 0.5, max: 8}\n"}};
  for (const auto& [file, parameter] : cases) {
    TuningProblem problem = problem_of(tuning_text(file, parameter, "{tracking: 1, formation: 1}"));
    std::vector<double> x0 = {problem.parameters[0].initial};
    const SetEvaluation e = problem.train->evaluate(x0.data(), false, true);
    const MemberModel& mm = problem.train->members()[0];
    const std::string text = write_scenario_yaml(mm.scenario);
    EXPECT_NE(text.find("stop_at_target: false"), std::string::npos);
    const auto run = experiments::simulate(load_scenario_text(text, "resolved.yaml", reg), reg);
    EXPECT_EQ(run.trajectory_hash, e.outcomes[0].trajectory_hash) << file;
    EXPECT_EQ(run.summary.steps, mm.cost.steps) << file;  // the whole horizon, past the arrival
  }
}

TEST(TuningSimulator, NormalisedTermsAreTheirWeightsAtTheInitialValues) {
  TuningProblem problem = problem_of(tuning_text(write_temp("graph.yaml", graph_scenario()), kSevenGains,
                                                 "{tracking: 2, formation: 0.5, effort: 0.25}"));
  std::vector<double> x0;
  for (const TunedParameter& p : problem.parameters) x0.push_back(p.initial);
  const SetEvaluation e = problem.train->evaluate(x0.data(), false);
  EXPECT_NEAR(e.terms[static_cast<int>(CostTerm::tracking)], 2.0, 1e-12);
  EXPECT_NEAR(e.terms[static_cast<int>(CostTerm::formation)], 0.5, 1e-12);
  EXPECT_NEAR(e.terms[static_cast<int>(CostTerm::effort)], 0.25, 1e-12);
  EXPECT_NEAR(e.cost, 2.75, 1e-12);
  // Raw terms: the weight times the unweighted term.
  for (CostTerm t : {CostTerm::tracking, CostTerm::formation, CostTerm::effort})
    EXPECT_NEAR(e.raw_terms[static_cast<int>(t)], problem.spec.cost.weight(t) * e.unweighted[static_cast<int>(t)],
                1e-12 * e.raw_terms[static_cast<int>(t)]);
}

TEST(TuningSimulator, SharedKeysTakeOneValue) {
  TuningProblem problem = problem_of(tuning_text(
      write_temp("graph.yaml", graph_scenario()),
      "  - {keys: ['formation.followers[r2].law.k_l', 'formation.followers[r3].law.k_a', "
      "'formation.followers[r3].law.k_b'], min: 0.5, max: 8}\n",
      "{tracking: 1, formation: 1}"));
  ASSERT_EQ(problem.parameters.size(), 1u);
  EXPECT_EQ(problem.train->members()[0].bindings[0].options.size(), 3u);
  EXPECT_TRUE(problem.parameters[0].automatic);
  expect_gradient_matches(problem, 1e-5);
}

TEST(TuningSimulator, MultiStartIsSeededAndJobsChangeNothing) {
  const std::string text = tuning_text(write_temp("graph.yaml", graph_scenario()),
                                       "  - {key: leader.tracking.k1, min: 0.5, max: 8}\n"
                                       "  - {key: 'formation.followers[r2].law.k_l', min: 0.5, max: 8}\n",
                                       "{tracking: 1, formation: 1}", "multi_start: 3\n");
  TuningSpec spec = load_tuning_text(text, "t.yaml", kTuningDir);
  spec.backend.threads = 1;
  TuningProblem one = build_problem(spec, experiments::strategies());
  const TuningResult a = tune(one);
  spec.backend.threads = 2;
  TuningProblem two = build_problem(spec, experiments::strategies());
  const TuningResult b = tune(two);
  ASSERT_EQ(a.starts.size(), 3u);
  ASSERT_EQ(b.starts.size(), 3u);
  for (std::size_t s = 0; s < 3; ++s) {
    EXPECT_EQ(a.starts[s].initial, b.starts[s].initial);
    EXPECT_EQ(a.starts[s].final, b.starts[s].final);
    EXPECT_EQ(a.starts[s].train_cost, b.starts[s].train_cost);
  }
  EXPECT_EQ(a.final, b.final);
  EXPECT_EQ(a.best_start, b.best_start);
  // The first start is the initial values; the others a Latin hypercube: one per stratum of each range.
  const auto points = start_points(one.parameters, 5, 7);
  EXPECT_EQ(points[0][0], one.parameters[0].initial);
  for (std::size_t p = 0; p < 2; ++p) {
    std::set<int> strata;
    for (std::size_t k = 1; k < points.size(); ++k)
      strata.insert(static_cast<int>((points[k][p] - 0.5) / (7.5 / 4.0)));
    EXPECT_EQ(strata.size(), 4u);
  }
}

// Twelve parameters (two Jet runs of up to 8 gains and a reference option
// by central differences) over two short perturbed five-robot wedges: every
// kind of run an evaluation makes, so that --jobs spreads all of them.
std::string wedge_tuning_text(int threads) {
  std::string params;
  for (const char* k : {"leader.tracking.k1", "leader.tracking.k2", "leader.tracking.k3"})
    params += std::string("  - {key: ") + k + ", min: 0.5, max: 60}\n";
  for (const char* r : {"r2", "r3", "r4"})
    for (const char* g : {"k_l", "k_psi"})
      params += std::string("  - {key: 'formation.followers[") + r + "].law." + g + "', min: 0.2, max: 10}\n";
  params += "  - {key: 'formation.followers[r5].law.k_a', min: 0.2, max: 10}\n"
            "  - {key: 'formation.followers[r5].law.k_b', min: 0.2, max: 10}\n"
            "  - {key: leader.reference.speed, min: 0.1, max: 0.3}\n";
  const std::string family = "{base: ../scenarios/wedge5.yaml, seeds: SEEDS, start_offset: 0.1, follower_offset: 0.04, "
                             "follower_heading_deg: 15}, set: [simulation.duration=2]";
  auto with = [&](const std::string& seeds) {
    std::string f = family;
    f.replace(f.find("SEEDS"), 5, seeds);
    return f;
  };
  return "name: w\nseed: 5\nhorizon_tail: 0.5\nbackend: {type: ceres, max_iterations: 1, threads: " +
         std::to_string(threads) + "}\nparameters:\n" + params + "train: {family: " + with("[1, 2]") +
         "}\ntest: {family: " + with("[101]") + "}\ncost: {tracking: 1, formation: 1, effort: 0.1, limit_violation: 1, clearance_barrier: 1, "
         "safety_distance: 0.3, scales: {limit_violation: 1.0e-4, clearance_barrier: 1.0e-4}}\n";
}

TEST(TuningSimulator, JobsChangeNothingInASingleStartWithEveryKindOfRun) {
  std::vector<TuningResult> results;
  for (const int threads : {1, 2, 3}) {
    TuningProblem problem = problem_of(wedge_tuning_text(threads));
    if (threads == 1) {
      ASSERT_EQ(problem.parameters.size(), 12u);
      for (std::size_t p = 0; p < 11; ++p) EXPECT_TRUE(problem.parameters[p].automatic) << p;
      EXPECT_FALSE(problem.parameters[11].automatic);  // a reference option: central differences
    }
    results.push_back(tune(problem));
  }
  const TuningResult& a = results[0];
  ASSERT_GE(a.jacobian_evaluations, 2);
  for (std::size_t k = 1; k < results.size(); ++k) {
    const TuningResult& b = results[k];
    SCOPED_TRACE("threads " + std::to_string(k + 1));
    EXPECT_EQ(a.final, b.final);
    EXPECT_EQ(a.evaluations, b.evaluations);
    EXPECT_EQ(a.jacobian_evaluations, b.jacobian_evaluations);
    EXPECT_EQ(a.rollouts, b.rollouts);
    ASSERT_EQ(a.history.size(), b.history.size());
    for (std::size_t h = 0; h < a.history.size(); ++h) {
      EXPECT_EQ(a.history[h].train_cost, b.history[h].train_cost) << h;
      EXPECT_EQ(a.history[h].test_cost, b.history[h].test_cost) << h;
    }
    for (auto [x, y] : {std::pair{&a.train_final, &b.train_final}, std::pair{&a.test_final, &b.test_final},
                        std::pair{&a.train_initial, &b.train_initial}}) {
      EXPECT_EQ(x->cost, y->cost);
      EXPECT_EQ(x->unweighted, y->unweighted);
      ASSERT_EQ(x->outcomes.size(), y->outcomes.size());
      for (std::size_t i = 0; i < x->outcomes.size(); ++i) EXPECT_EQ(x->outcomes[i].trajectory_hash, y->outcomes[i].trajectory_hash);
    }
  }
}

// What the Ceres backend hands its solver: each scenario's block reduced to
// n + 1 rows has the full block's cost |r|^2, gradient J^T r and Gauss-Newton
// matrix J^T J (up to rounding), and the shape [R; 0] with R upper triangular.
TEST(TuningSimulator, ReducedBlocksHaveTheCostGradientAndGaussNewtonMatrixOfTheFullOnes) {
  TuningProblem problem = problem_of(wedge_tuning_text(2));
  std::vector<double> x;
  for (const TunedParameter& p : problem.parameters) x.push_back(p.initial * 1.05);
  const SetEvaluation full = problem.train->evaluate(x.data(), true);
  const SetEvaluation reduced = problem.train->evaluate(x.data(), true, false, true);
  ASSERT_TRUE(full.ok);
  EXPECT_EQ(full.cost, reduced.cost);
  EXPECT_TRUE(reduced.jacobians.empty());
  const std::size_t n = x.size();
  ASSERT_EQ(reduced.reduced_residuals.size(), 2u);
  for (std::size_t s = 0; s < 2; ++s) {
    const std::vector<double>& r = full.residuals[s];
    const std::vector<double>& j = full.jacobians[s];
    const std::vector<double>& rr = reduced.reduced_residuals[s];
    const std::vector<double>& jr = reduced.reduced_jacobians[s];
    EXPECT_EQ(r, reduced.residuals[s]);
    ASSERT_GT(r.size(), 10 * n);
    ASSERT_EQ(rr.size(), n + 1);
    ASSERT_EQ(jr.size(), (n + 1) * n);
    auto dot = [](const std::vector<double>& v) {
      double sum = 0.0;
      for (double e : v) sum += e * e;
      return sum;
    };
    EXPECT_NEAR(dot(rr), dot(r), 1e-12 * dot(r));
    for (std::size_t row = 0; row <= n; ++row)
      for (std::size_t c = 0; c < std::min(row, n); ++c) EXPECT_EQ(jr[row * n + c], 0.0) << row << ", " << c;
    double scale = 0.0;
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t q = 0; q < n; ++q) {
        double a = 0.0, b = 0.0;
        for (std::size_t row = 0; row < r.size(); ++row) a += j[row * n + p] * j[row * n + q];
        for (std::size_t row = 0; row <= n; ++row) b += jr[row * n + p] * jr[row * n + q];
        if (p == q) scale = std::max(scale, a);
        EXPECT_NEAR(a, b, 1e-10 * std::max(std::abs(a), 1e-300) + 1e-12 * scale) << "J^T J (" << p << ", " << q << ")";
      }
    for (std::size_t p = 0; p < n; ++p) {
      double a = 0.0, b = 0.0, norm = 0.0;
      for (std::size_t row = 0; row < r.size(); ++row) {
        a += j[row * n + p] * r[row];
        norm += j[row * n + p] * j[row * n + p];
      }
      for (std::size_t row = 0; row <= n; ++row) b += jr[row * n + p] * rr[row];
      EXPECT_NEAR(a, b, 1e-10 * std::sqrt(norm * dot(r))) << "J^T r (" << p << ")";
    }
  }
}

// An evaluator keeps its runs' buffers from one evaluation to the next
// (set_evaluator.cpp, Buffers): nothing of an earlier evaluation may reach a
// later one. The same points in another order, with and without derivatives
// and reduction, on one evaluator give bit-for-bit what a fresh copy gives
// for each point on its own.
TEST(TuningSimulator, ReusedBuffersChangeNoEvaluation) {
  TuningProblem problem = problem_of(wedge_tuning_text(2));
  std::vector<double> x0, x1;
  for (const TunedParameter& p : problem.parameters) {
    x0.push_back(p.initial);
    x1.push_back(p.initial * 1.1);
  }
  struct Call {
    const std::vector<double>* x;
    bool jacobians, reduce;
  };
  const std::vector<Call> calls = {{&x0, true, true}, {&x1, false, false}, {&x1, true, false},
                                   {&x0, false, false}, {&x1, true, true}, {&x0, true, true}};
  const SetEvaluator& reused = *problem.train;
  SetEvaluation into;  // evaluate_into, as the backends call it: its vectors are reused too
  for (std::size_t c = 0; c < calls.size(); ++c) {
    SCOPED_TRACE("call " + std::to_string(c));
    const Call& call = calls[c];
    const SetEvaluator fresh(reused);
    const SetEvaluation want = fresh.evaluate(call.x->data(), call.jacobians, false, call.reduce);
    reused.evaluate_into(into, call.x->data(), call.jacobians, false, call.reduce);
    const SetEvaluation* got = &into;
    EXPECT_EQ(got->cost, want.cost);
    EXPECT_EQ(got->terms, want.terms);
    EXPECT_EQ(got->raw_terms, want.raw_terms);
    EXPECT_EQ(got->scenario_cost, want.scenario_cost);
    EXPECT_EQ(got->constraint_cost, want.constraint_cost);
    EXPECT_EQ(got->residuals, want.residuals);
    EXPECT_EQ(got->jacobians, want.jacobians);
    EXPECT_EQ(got->reduced_residuals, want.reduced_residuals);
    EXPECT_EQ(got->reduced_jacobians, want.reduced_jacobians);
    EXPECT_EQ(got->min_clearance, want.min_clearance);
    EXPECT_EQ(got->mean_time_to_target, want.mean_time_to_target);
    EXPECT_EQ(call.jacobians && !call.reduce, !into.jacobians.empty());
    EXPECT_EQ(call.jacobians && call.reduce, !into.reduced_residuals.empty());
  }
}

}  // namespace
}  // namespace lcform::tuning
