// Registries of strategies, chosen by their `type:` name in a scenario. A
// strategy library registers its strategies with an explicit call
// (`lcform::controllers::register_strategies(...)`), so that nothing depends
// on static initialisation order or on the linker keeping unused objects,
// and core knows no strategy by name.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "lcform/core/formation_controller.hpp"
#include "lcform/core/params.hpp"
#include "lcform/core/reference_generator.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/tracking_controller.hpp"

namespace lcform {

template <class Interface>
class Registry {
 public:
  struct Entry {
    std::string name;
    std::string description;
    std::vector<ParamInfo> params;
    std::function<std::unique_ptr<Interface>(const ParamValues&)> create;
  };

  void add(Entry entry) {
    std::string key = entry.name;
    entries_[key] = std::move(entry);
  }

  /// Registers a strategy class `Impl` with `Impl::Options`, a static
  /// `param_table()` and a constructor from Options.
  template <class Impl>
  void add(std::string name, std::string description) {
    Entry e;
    e.name = std::move(name);
    e.description = std::move(description);
    e.params = Impl::param_table().infos();
    e.create = [](const ParamValues& values) -> std::unique_ptr<Interface> {
      return std::make_unique<Impl>(Impl::param_table().build(values));
    };
    add(std::move(e));
  }

  const Entry* find(const std::string& name) const {
    const auto it = entries_.find(name);
    return it == entries_.end() ? nullptr : &it->second;
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [name, entry] : entries_) out.push_back(name);
    return out;
  }

  const std::map<std::string, Entry>& entries() const { return entries_; }

 private:
  std::map<std::string, Entry> entries_;
};

/// A named formation topology (the seed's Fig. 3) that expands into followers.
struct FormationPreset {
  std::string name;
  std::string description;
  int num_robots = 3;
  std::vector<ParamInfo> params;  // set-points and gains the preset takes
  /// Followers for the given (validated, defaults filled) preset values; the
  /// laws' remaining options come from `laws`' declared defaults.
  std::function<std::vector<FollowerConfig>(const ParamValues&, const Registry<FormationController>& laws)> expand;
};

/// Every kind of strategy a scenario can name.
struct StrategyRegistry {
  Registry<ReferenceGenerator> references;
  Registry<TrackingController> trackers;
  Registry<FormationController> formations;
  std::map<std::string, FormationPreset> formation_presets;
};

/// The declared defaults of a registry entry as complete parameter values.
inline ParamValues default_values(const std::vector<ParamInfo>& params) {
  ParamValues values;
  for (const ParamInfo& p : params) values[p.name] = p.default_value;
  return values;
}

}  // namespace lcform
