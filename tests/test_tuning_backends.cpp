// Both tuning backends on a problem whose optimum is known: the gains that
// reproduce trajectories generated (by lcform::Simulator) with known gains,
// the robots started off the reference's heading and off their set-points so
// that the gains are identifiable. Also: bounds hold (an optimum outside
// them ends on the bound, and is reported so), and the same seed gives the
// same result.
#include <gtest/gtest.h>

#include <cmath>

#include "lcform/experiments/strategies.hpp"
#include "lcform/tuning/tuner.hpp"

namespace lcform::tuning {
namespace {

// Known gains: k_l = 3, k_psi = 1.2 (preset), k3 = 6 (leader); started from paper.yaml's 2, 2, 10.
std::string recovery_file(const std::string& backend, const std::string& algorithm, double k_l_max = 8.0) {
  return "name: recovery\nseed: 5\nhorizon_tail: 0\n"
         "backend: {type: " + backend + ", algorithm: " + algorithm + ", max_iterations: 40, max_evaluations: 300,"
         " function_tolerance: 1.0e-14, parameter_tolerance: 1.0e-10, threads: 2}\n"
         "parameters:\n"
         "  - {key: formation.k_l, min: 0.5, max: " + std::to_string(k_l_max) + "}\n"
         "  - {key: formation.k_psi, min: 0.5, max: 8}\n"
         "  - {key: leader.tracking.k3, min: 1, max: 30}\n"
         "train:\n"
         "  family: {base: ../scenarios/paper.yaml, seeds: [1, 2], start_heading_deg: 25, follower_offset: 0.04,"
         " follower_heading_deg: 20}\n"
         "  set: [simulation.duration=6]\n"
         "test:\n"
         "  family: {base: ../scenarios/paper.yaml, seeds: [3], start_heading_deg: 25, follower_offset: 0.04,"
         " follower_heading_deg: 20}\n"
         "  set: [simulation.duration=6]\n"
         "cost:\n"
         "  tracking: 0\n  formation: 0\n"
         "  trajectory_fit: {weight: 1.0e4, set: [formation.k_l=3, formation.k_psi=1.2, leader.tracking.k3=6]}\n";
}

TuningResult run(const std::string& text) {
  const TuningSpec spec =
      load_tuning_text(text, "recovery.yaml", std::string(LCFORM_SOURCE_DIR) + "/experiments/tuning");
  TuningProblem problem = build_problem(spec, experiments::strategies());
  for (const TunedParameter& p : problem.parameters) EXPECT_TRUE(p.automatic) << p.spec.name();
  return tune(problem);
}

const double kTruth[3] = {3.0, 1.2, 6.0};

TEST(TuningBackends, CeresRecoversKnownGains) {
  const TuningResult r = run(recovery_file("ceres", "levenberg_marquardt"));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.final[i], kTruth[i], 1e-4 * kTruth[i]) << "parameter " << i;
  EXPECT_LT(r.train_final.cost, 1e-10 * r.train_initial.cost);
  EXPECT_LT(r.test_final.cost, 1e-8 * r.test_initial.cost);  // the held-out member is fitted too
  EXPECT_GT(r.jacobian_evaluations, 0);
}

TEST(TuningBackends, NloptBobyqaRecoversKnownGains) {
  const TuningResult r = run(recovery_file("nlopt", "bobyqa"));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.final[i], kTruth[i], 1e-3 * kTruth[i]) << "parameter " << i;
  EXPECT_LE(r.evaluations, 301);
  EXPECT_EQ(r.jacobian_evaluations, 0);
}

TEST(TuningBackends, BoundsHoldAndAreReported) {
  for (const char* backend : {"ceres", "nlopt"}) {
    const TuningResult r = run(recovery_file(backend, backend == std::string("ceres") ? "levenberg_marquardt" : "bobyqa", 2.5));
    EXPECT_LE(r.final[0], 2.5) << backend;  // the optimum k_l = 3 lies outside [0.5, 2.5]
    EXPECT_NEAR(r.final[0], 2.5, 1e-6) << backend;
    EXPECT_EQ(r.on_bound[0], 1) << backend;
    EXPECT_EQ(r.on_bound[1], 0) << backend;
    EXPECT_GE(r.final[1], 0.5);
    EXPECT_GE(r.final[2], 1.0);
    EXPECT_LE(r.final[2], 30.0);
  }
}

TEST(TuningBackends, SameSeedSameResult) {
  for (const char* alg : {"crs2_lm", "levenberg_marquardt"}) {
    const std::string backend = alg == std::string("crs2_lm") ? "nlopt" : "ceres";
    std::string text = recovery_file(backend, alg);
    text.replace(text.find("max_evaluations: 300"), 20, "max_evaluations: 120");
    const TuningResult a = run(text);
    const TuningResult b = run(text);
    ASSERT_EQ(a.history.size(), b.history.size()) << alg;
    for (std::size_t i = 0; i < a.history.size(); ++i) EXPECT_EQ(a.history[i].train_cost, b.history[i].train_cost) << alg;
    for (int i = 0; i < 3; ++i) EXPECT_EQ(a.final[i], b.final[i]) << alg;
  }
}

}  // namespace
}  // namespace lcform::tuning
