// Reading a strategy's declared options (strategy_reader.hpp).
#include "strategy_reader.hpp"

#include <cmath>

#include "lcform/core/divergence.hpp"

namespace lcform::detail {

/// The declared parameters of a strategy from the map `node` (its `type:`
/// excepted); absent ones take their defaults.
ParamValues read_params(YamlReader& r, const YAML::Node& node, const std::string& key,
                        const std::vector<ParamInfo>& params, std::vector<std::string> allowed) {
  for (const ParamInfo& p : params) allowed.push_back(p.name);
  r.check_map(node, key, allowed);
  ParamValues values;
  for (const ParamInfo& p : params) {
    const YAML::Node value = node[p.name];
    if (!value) {
      values[p.name] = p.default_value;
    } else if (const auto v = r.param(value, child_key(key, p.name), p)) {
      // A speed beyond the physical envelope (divergence.hpp) is no speed a
      // robot can be asked for: refused here rather than ending the run invalid.
      if (p.kind == ParamKind::real && p.unit == "m/s" && std::abs(std::get<double>(*v)) > kDivergenceSpeed)
        r.error(child_key(key, p.name), ErrorKind::out_of_range,
                "a speed of at most " + std::to_string(static_cast<int>(kDivergenceSpeed)) +
                    " m/s (the physical envelope of a run), got " + value.Scalar(),
                &value);
      else
        values[p.name] = *v;
    }
  }
  return values;
}


}  // namespace lcform::detail
