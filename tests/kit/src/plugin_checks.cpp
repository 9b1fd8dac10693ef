// The conformance kit's plugin and tuning checks (plugin_checks.hpp).
#include "lcform/testing/plugin_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

#include "lcform/experiments/plugins.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/tuning/tuning_problem.hpp"
#include "lcform/tuning/tuning_spec.hpp"

namespace lcform::testing {

namespace {

/// Loads a plugin; a refusal is a test failure with lcform's own message.
const experiments::LoadedPlugin* load(const std::string& file) {
  try {
    return &experiments::load_plugin(file);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "lcform refuses the plugin: " << e.what();
    return nullptr;
  }
}

}  // namespace

int expect_plugin_conforms(const std::string& plugin_file, const ConformanceOptions& options) {
  SCOPED_TRACE("plugin " + plugin_file);
  const experiments::LoadedPlugin* plugin = load(plugin_file);
  if (plugin == nullptr) return 0;
  EXPECT_FALSE(plugin->strategies.empty()) << "the plugin registers no strategy";
  // Its entries carry the plugin's absolute path as their origin.
  return expect_registry_conforms(experiments::strategies(), plugin->path, options);
}

void expect_tuning_gradient_exact(const std::string& tuning_file, double tolerance) {
  SCOPED_TRACE("tuning file " + tuning_file);
  tuning::TuningProblem problem;
  try {
    for (const experiments::DeclaredPlugin& p : experiments::declared_plugins(tuning_file))
      if (load(p.path) == nullptr) return;
    problem = tuning::build_problem(tuning::load_tuning_file(tuning_file), experiments::strategies());
  } catch (const std::exception& e) {
    FAIL() << "lcform refuses the tuning file: " << e.what();
  }
  ASSERT_FALSE(problem.parameters.empty());
  for (std::size_t p = 0; p < problem.parameters.size(); ++p) {
    std::string why;
    for (const tuning::MemberModel& m : problem.train->members())
      if (!m.bindings[p].automatic) why += "\n  " + m.member.label + ": " + m.bindings[p].numeric_reason;
    EXPECT_TRUE(problem.parameters[p].automatic)
        << problem.parameters[p].spec.name() << " is differentiated by central differences:" << why;
  }
  std::vector<double> x;
  for (const tuning::TunedParameter& p : problem.parameters) x.push_back(p.initial * 1.05);
  expect_cost_gradient_matches(problem, x, tolerance, 1e-3, /*depends=*/false);
}

void expect_cost_gradient_matches(const tuning::TuningProblem& problem, const std::vector<double>& x, double tolerance,
                                  double floor, bool depends) {
  const tuning::SetEvaluation e = problem.train->evaluate(x.data(), true);
  ASSERT_TRUE(e.ok) << "a training run did not finish with finite residuals";
  ASSERT_TRUE(std::isfinite(e.cost));
  const std::size_t n = x.size();
  std::vector<double> gradient(n, 0.0);
  for (std::size_t s = 0; s < e.residuals.size(); ++s)
    for (std::size_t row = 0; row < e.residuals[s].size(); ++row)
      for (std::size_t p = 0; p < n; ++p) gradient[p] += 2.0 * e.residuals[s][row] * e.jacobians[s][row * n + p];
  double norm = 0.0;
  for (double g : gradient) norm += g * g;
  norm = std::sqrt(norm);
  EXPECT_GT(norm, 0.0) << "the cost does not depend on the tuned parameters";
  for (std::size_t p = 0; p < n; ++p) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[p]));
    std::vector<double> xp = x, xm = x;
    xp[p] += h;
    xm[p] -= h;
    const double fd =
        (problem.train->evaluate(xp.data(), false).cost - problem.train->evaluate(xm.data(), false).cost) / (2.0 * h);
    if (depends) {
      EXPECT_NE(fd, 0.0) << problem.parameters[p].spec.name() << ": the cost depends on it";
    }
    EXPECT_NEAR(gradient[p], fd, tolerance * std::max(std::abs(fd), floor * norm))
        << problem.parameters[p].spec.name() << ": from the Jacobians " << gradient[p] << ", central difference " << fd;
  }
}

}  // namespace lcform::testing
