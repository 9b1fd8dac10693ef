// libFuzzer target for the scenario loader and validator: any bytes given to
// load_scenario_text either load or throw lcform::ScenarioError. Any other
// exception, a crash, or a report of AddressSanitizer or
// UndefinedBehaviorSanitizer is a bug. A scenario that loads must also write
// itself back (write_scenario_yaml) and load again.
//
// Built only with clang (LCFORM_BUILD_FUZZERS, see quickstart.sh fuzz); the
// seed corpus is experiments/scenarios/*.yaml and tests/bad_inputs/*.yaml.
// An input that crashed becomes tests/bad_inputs/fuzz_<what>.yaml with a row
// in tests/test_bad_inputs.cpp.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "lcform/controllers/formation_presets.hpp"
#include "lcform/controllers/register.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/planners/register.hpp"

namespace {

const lcform::StrategyRegistry& registry() {
  static const lcform::StrategyRegistry r = [] {
    lcform::StrategyRegistry reg;
    lcform::controllers::register_strategies(reg);
    lcform::controllers::register_formation_presets(reg);
    lcform::planners::register_strategies(reg);
    return reg;
  }();
  return r;
}

[[noreturn]] void bug(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_scenario_loader: %s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  lcform::Scenario scenario;
  try {
    scenario = lcform::load_scenario_text(text, "fuzz.yaml", registry());
  } catch (const lcform::ScenarioError& e) {
    if (e.issues().empty()) bug("ScenarioError without issues", e.what());
    return 0;
  } catch (const std::exception& e) {
    bug("exception other than ScenarioError", e.what());
  }
  // A valid scenario writes itself back and reloads.
  std::string resolved;
  try {
    resolved = lcform::write_scenario_yaml(scenario);
    lcform::load_scenario_text(resolved, "fuzz.resolved.yaml", registry());
  } catch (const lcform::ScenarioError& e) {
    bug("the resolved scenario does not reload", std::string(e.what()) + "\n--- resolved:\n" + resolved);
  } catch (const std::exception& e) {
    bug("exception writing or reloading the resolved scenario", e.what());
  }
  return 0;
}
