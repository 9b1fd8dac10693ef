// Reading a strategy (`type:` and its declared options) from a YAML map, and
// running a strategy's own checks: one implementation for the scenario
// loader and the formation schedule reader (a schedule's new graph names
// formation laws as `formation.followers` does). Private to lcform_core.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "lcform/core/params.hpp"
#include "lcform/core/registry.hpp"
#include "lcform/core/strategy_config.hpp"
#include "lcform/core/yaml_reader.hpp"

namespace lcform::detail {

/// The declared parameters of a strategy from the map `node` (its `type:`
/// excepted); absent ones take their defaults.
ParamValues read_params(YamlReader& r, const YAML::Node& node, const std::string& key,
                        const std::vector<ParamInfo>& params, std::vector<std::string> allowed);

/// Runs a strategy's own checks (Registry::Entry::check) and records its problems under `key`.
template <class Entry>
void check_strategy(YamlReader& r, const Entry& entry, const ParamValues& values, const std::string& key,
                    const StrategyCheckContext& context, const YAML::Node& node) {
  if (!entry.check || values.size() != entry.params.size()) return;  // incomplete values: already reported
  for (const StrategyProblem& p : entry.check(values, context))
    r.error(p.key.empty() ? key : key + (p.key.front() == '[' ? "" : ".") + p.key, ErrorKind::infeasible, p.reason,
            &node);
}

template <class Registry>
std::optional<StrategyConfig> read_strategy(YamlReader& r, const YAML::Node& node, const std::string& key,
                                            const Registry& registry, const char* what) {
  if (!node) {
    r.error(key, ErrorKind::missing_key, std::string("required: a map with the ") + what + "'s `type:`");
    return std::nullopt;
  }
  if (!node.IsMap()) {
    r.error(key, ErrorKind::wrong_type, "expected a map with `type:` and the strategy's options", &node);
    return std::nullopt;
  }
  const YAML::Node type_node = node["type"];
  if (!type_node) {
    r.error(child_key(key, "type"), ErrorKind::missing_key, std::string("required: the ") + what + "'s name", &node);
    return std::nullopt;
  }
  const auto type = r.text(type_node, child_key(key, "type"));
  if (!type) return std::nullopt;
  const auto* entry = registry.find(*type);
  const std::vector<std::string> names = registry.names();
  if (entry == nullptr) {
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    std::string reason = "no " + std::string(what) + " named '" + *type + "'";
    if (const auto guess = closest_match(*type, names)) reason += " (did you mean '" + *guess + "'?)";
    r.error(child_key(key, "type"), ErrorKind::unknown_strategy, reason + "; known: " + known, &type_node);
    return std::nullopt;
  }
  StrategyConfig cfg;
  cfg.type = *type;
  cfg.params = read_params(r, node, key, entry->params, {"type"});
  return cfg;
}

}  // namespace lcform::detail
