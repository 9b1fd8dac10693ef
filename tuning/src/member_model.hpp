// Private to lcform_tuning: preparing the scenarios of a tuning set
// (member_model.cpp) and the texts of numbers and overrides they share.
#pragma once

#include <string>
#include <vector>

#include "lcform/tuning/tuning_problem.hpp"

namespace lcform::tuning {

/// %.17g: a double's text that reads back to the same double.
std::string number_text(double v);

/// `base` with every key of every parameter at x.
std::vector<Override> with_values(std::vector<Override> base, const std::vector<TunedParameter>& parameters,
                                  const double* x);

/// The member's scenario with `overrides` (throws ScenarioError).
Scenario load_member(const ScenarioMember& member, const std::vector<Override>& overrides,
                     const StrategyRegistry& registry);

/// How a parameter's keys reach a scenario, found by loading it with the keys
/// at two values a != b and comparing the resolved scenarios.
struct Binding {
  ParameterBinding binding;
  Range declared;     // the intersection of the declared ranges of the options set
  std::string error;  // a key that is not a tunable option (then nothing else is meaningful)
};
Binding bind_parameter(const ScenarioMember& member, const std::vector<Override>& base, const ParameterSpec& p,
                       double a, double b, const StrategyRegistry& registry);

/// One member at the initial values: its horizon, bindings, cost model (the
/// factors are set later, once the scales are known). `declared` receives the
/// declared range of each parameter's options. Throws ScenarioError under the tuning file's keys.
MemberModel make_member(const ScenarioMember& member, const std::string& set_key, const TuningSpec& spec,
                        const std::vector<TunedParameter>& parameters, const StrategyRegistry& registry,
                        std::vector<Range>* declared = nullptr);

}  // namespace lcform::tuning
