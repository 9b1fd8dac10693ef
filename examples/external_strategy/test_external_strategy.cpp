// The plugin's tests, with lcform's conformance kit: the built plugin file,
// loaded as `lcform --plugin` loads it, and each of its strategies checked
// as lcform checks its own (declarations, finite commands on random and
// degenerate geometry, set-points measured exactly where the law places a
// follower, the generator's life cycle; for the templated law, the Jet
// instance's values and derivatives against central differences); then the
// tuning file's gains get exact derivatives through a whole run, and the
// tuner's gradient matches central differences of the cost.
#include <gtest/gtest.h>

#include "lcform/experiments/strategies.hpp"
#include "lcform/testing/plugin_checks.hpp"

TEST(ExternalStrategy, PluginConforms) {
  EXPECT_EQ(lcform::testing::expect_plugin_conforms(EXTERNAL_PLUGIN), 2);  // vortex_field, saturated_bearing
  const auto* law = lcform::experiments::strategies().formations.find("saturated_bearing");
  ASSERT_NE(law, nullptr);
  EXPECT_TRUE(law->templated());  // double and Jet: the tuner differentiates through it
}

TEST(ExternalStrategy, TunerDifferentiatesTheLawExactly) {
  lcform::testing::expect_tuning_gradient_exact(EXTERNAL_TUNING_FILE);
}
