// libFuzzer target for the suite loader (`lcform compare SUITE.yaml`): any
// bytes given to load_suite_text either load or throw lcform::ScenarioError
// with at least one issue. Any other exception, a crash, a timeout or a
// sanitizer report is a bug. Relative base_scenario paths resolve from
// experiments/suites, as the shipped suites' do.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "fuzz_common.hpp"
#include "lcform/experiments/compare_suite.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    lcform::experiments::load_suite_text(text, "fuzz_suite.yaml", std::string(LCFORM_SOURCE_DIR) + "/experiments/suites",
                                         lcform::fuzz::registry());
  } catch (const lcform::ScenarioError& e) {
    if (e.issues().empty()) lcform::fuzz::bug("fuzz_suite_loader", "ScenarioError without issues", e.what());
  } catch (const std::exception& e) {
    lcform::fuzz::bug("fuzz_suite_loader", "exception other than ScenarioError", e.what());
  }
  return 0;
}
