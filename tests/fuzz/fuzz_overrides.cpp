// libFuzzer target for the `--set key.path=value` grammar: the input is one
// override per line, parsed (parse_override) and applied to the paper's
// scenario (load_scenario_file with those overrides), as `lcform run --set`
// does. Every line either parses or throws lcform::ScenarioError; the
// scenario then loads or throws ScenarioError. Nothing else may happen.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/core/yaml_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string paper =
      lcform::read_input_file(std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml");
  const std::string text(reinterpret_cast<const char*>(data), size);
  lcform::LoadOptions options;
  std::istringstream lines(text);
  try {
    for (std::string line; std::getline(lines, line) && options.overrides.size() < 16;)
      options.overrides.push_back(lcform::parse_override(line));
    lcform::load_scenario_text(paper, "paper.yaml", lcform::fuzz::registry(), options);
  } catch (const lcform::ScenarioError& e) {
    if (e.issues().empty()) lcform::fuzz::bug("fuzz_overrides", "ScenarioError without issues", e.what());
  } catch (const std::exception& e) {
    lcform::fuzz::bug("fuzz_overrides", "exception other than ScenarioError", e.what());
  }
  return 0;
}
