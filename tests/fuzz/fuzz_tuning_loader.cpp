// libFuzzer target for the tuning loader (`lcform tune TUNE.yaml`): any bytes
// given to load_tuning_text either load or throw lcform::ScenarioError with
// at least one issue; a file that loads with a few scenarios is also built
// into a problem (its scenarios loaded), under the same contract. Relative
// scenario paths resolve from experiments/tuning.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "fuzz_common.hpp"
#include "lcform/tuning/tuning_problem.hpp"
#include "lcform/tuning/tuning_spec.hpp"

namespace {

std::size_t members(const lcform::tuning::ScenarioSetSpec& s) {
  return s.files.size() + (s.family ? s.family->seeds.size() : 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const lcform::tuning::TuningSpec spec =
        lcform::tuning::load_tuning_text(text, "fuzz_tune.yaml", std::string(LCFORM_SOURCE_DIR) + "/experiments/tuning");
    if (members(spec.train) + members(spec.test) <= 8) lcform::tuning::build_problem(spec, lcform::fuzz::registry());
  } catch (const lcform::ScenarioError& e) {
    if (e.issues().empty()) lcform::fuzz::bug("fuzz_tuning_loader", "ScenarioError without issues", e.what());
  } catch (const std::exception& e) {
    lcform::fuzz::bug("fuzz_tuning_loader", "exception other than ScenarioError", e.what());
  }
  return 0;
}
