// The conformance kit's checks of a built plugin file and of the tuner's
// exact derivatives through it (lcform::testing, as conformance.hpp), each
// one call in a GoogleTest test body of a plugin's own tests:
//
//   TEST(MyPlugin, Conforms) {
//     EXPECT_GT(lcform::testing::expect_plugin_conforms("build/libmy_plugin.so"), 0);
//   }
//   TEST(MyPlugin, TunerGetsExactDerivatives) {
//     lcform::testing::expect_tuning_gradient_exact("my_tuning.yaml");
//   }
//
// expect_plugin_conforms loads the file as `lcform --plugin FILE` does (the
// ABI tag, the entry point, no clash with a registered name: any refusal is a
// test failure naming the reason) into the program's registry
// (lcform::experiments::strategies()) and runs expect_registry_conforms on
// every strategy it registered: the strategy of the plugin as lcform will
// run it, not a copy compiled into the test.
//
// expect_tuning_gradient_exact builds the tuning problem of a tuning file as
// `lcform tune FILE` does (its `plugins:` are loaded: naming the file here is
// the permission) and checks that every tuned parameter is differentiated
// exactly (on Jets; it fails with the tuner's reason where not) and that the
// gradient of the training set's cost, 2 J^T r at the initial values times
// 1.05 (off any symmetric point), matches central differences of the cost.
#pragma once

#include <string>
#include <vector>

#include "lcform/testing/conformance.hpp"
#include "lcform/tuning/tuning_problem.hpp"

namespace lcform::testing {

/// Loads the plugin `plugin_file` and checks every strategy it registered.
/// Returns how many (0 when it could not be loaded, which is a failure).
int expect_plugin_conforms(const std::string& plugin_file, const ConformanceOptions& options = {});

/// The tuner's exact derivatives for the tuning file `tuning_file` (see above).
/// `tolerance`: relative, of each gradient component against its central difference.
void expect_tuning_gradient_exact(const std::string& tuning_file, double tolerance = 1e-5);

/// The gradient of `problem`'s training cost at x, 2 sum_s J_s^T r_s from the
/// evaluator's Jacobians (exact or central differences, as each parameter is
/// differentiated), against a central difference of the cost (step 1e-6
/// max(1, |x_p|)) per parameter: within tolerance * max(|fd|, floor * |gradient|).
/// `depends`: also expect every central difference and the gradient to be non-zero.
void expect_cost_gradient_matches(const tuning::TuningProblem& problem, const std::vector<double>& x, double tolerance,
                                  double floor = 1e-3, bool depends = false);

}  // namespace lcform::testing
