// The conformance kit (lcform::testing), as OMPL's PlannerTest: the checks
// every strategy of a kind must pass, for the built-in strategies and for a
// plugin's own, each callable from a GoogleTest test body with one call:
//
//   TEST(MyPlugin, Conforms) {
//     lcform::StrategyRegistry registry;
//     my_register(registry);                      // the plugin's registration
//     lcform::testing::expect_registry_conforms(registry);
//   }
//
// What is checked, per kind:
// - every kind: each declared option has a description, its default lies in
//   its declared range (and among its choices), and the strategy builds from
//   its declared defaults and from no values at all;
// - tracking controllers: the command and the error are finite on random
//   poses and references (and on the reference itself), e3 in (-pi, pi];
// - formation laws: at least one leader and one constraint, each constraint
//   naming one of its leaders; the command and every sample finite on random
//   and degenerate geometry (l = 0, coincident leaders); bearings wrapped;
//   a pose placed on the set-points measures exactly the set-points;
// - reference generators: set-up on a world without obstacles succeeds and
//   2000 steps stay finite with v >= 0; clear() then setup() starts over; a
//   generator that needs a target refuses a world without one; among three
//   disc obstacles between start and target, set-up succeeds, 4000 steps stay
//   finite with v >= 0, and the reference of a generator that declares it
//   decides from the world (GeneratorSpecs::reactive or plans_ahead) never
//   enters an obstacle (analytic curves, neither, are not held to it);
// - faults: set-up and 500 steps of every stage on random states stay finite,
//   and a robot that is out stays out;
// - strategies written on the scalar template (tracking and formation laws):
//   the Jet instance gives the double instance's values, and its derivative
//   with respect to every tunable option matches central differences (the
//   tuner's exact derivatives through the strategy).
// Failures are reported as GoogleTest failures naming the strategy and the
// section of docs/extending.md that explains the check (installed as
// share/lcform/docs/extending.md); the file they name is the kit's source
// as installed, share/lcform/testing/<file>.cpp, relative to the prefix.
#pragma once

#include <cstdint>
#include <string>

#include "lcform/core/registry.hpp"

namespace lcform::testing {

struct ConformanceOptions {
  int trials = 1000;              // random cases per check
  std::uint64_t seed = 2024;      // of the random cases
  double head_offset = 0.05;      // d of the formation laws' follower [m]
  double derivative_tolerance = 1e-5;  // relative, Jet derivative against central differences (plus their round-off)
};

void expect_tracker_conforms(const StrategyRegistry& registry, const std::string& name,
                             const ConformanceOptions& options = {});
void expect_formation_law_conforms(const StrategyRegistry& registry, const std::string& name,
                                   const ConformanceOptions& options = {});
void expect_reference_conforms(const StrategyRegistry& registry, const std::string& name,
                               const ConformanceOptions& options = {});
void expect_fault_conforms(const StrategyRegistry& registry, const std::string& name,
                           const ConformanceOptions& options = {});

/// Every strategy of every kind in `registry` whose origin is `origin` (empty:
/// all of them; a plugin's strategies carry the plugin file as their origin).
/// Returns how many strategies were checked (a test should expect > 0).
int expect_registry_conforms(const StrategyRegistry& registry, const std::string& origin = "",
                             const ConformanceOptions& options = {});

}  // namespace lcform::testing
