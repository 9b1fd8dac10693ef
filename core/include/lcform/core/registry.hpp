// Registries of strategies, chosen by their `type:` name in a scenario. A
// strategy library registers its strategies with an explicit call
// (`lcform::controllers::register_strategies(...)`, or a plugin's entry
// point), so that nothing depends on static initialisation order or on the
// linker keeping unused objects, and core knows no strategy by name: what
// core needs to know of a strategy (which option is a decay rate, which law
// stands in for a follower that lost its leader) comes from the declarations.
//
// A strategy is either a double class (`add<Impl>`: Impl has `Options`, a
// static `param_table()` and a constructor from Options) or a class template
// written on the scalar (`add_templated<Impl>`: Impl<double> and Impl<Jet>,
// each as above); the second gives the tuner exact derivatives through it.
// Either may declare `static void check(const Options&, const StrategyCheckContext&,
// std::vector<StrategyProblem>*)` for checks that need the scenario (dt, robot names),
// and a reference generator `static void check_start(const Options&,
// const StartCheckContext&, std::vector<StrategyProblem>*)` for checks of the
// geometry at the start against its own set-up (docs/extending.md, "Checks").
// Every message about a strategy's own options is the strategy's: core
// names no strategy and no option of one.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "lcform/core/fault_model.hpp"
#include "lcform/core/formation_controller.hpp"
#include "lcform/core/params.hpp"
#include "lcform/core/reference_generator.hpp"
#include "lcform/core/safety_filter.hpp"
#include "lcform/core/scalar.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/tracking_controller.hpp"

namespace lcform {

/// What a strategy's own check sees of the scenario.
struct StrategyCheckContext {
  double dt = 0.01;                      // [s]
  std::vector<std::string> robot_names;  // in robot order; robots[0] leads
};

/// What a reference generator's start check sees: the team's world at t = 0,
/// the planning problem its set-up was given, and the set-up it made of it
/// (successful). All three live for the call only.
struct StartCheckContext {
  const World* world = nullptr;
  const PlanningProblem* problem = nullptr;
  const SetupResult* setup = nullptr;
};

/// A problem a strategy's check found: the option it concerns (a name, or a
/// path below it such as `dropouts[1].time`; empty: the strategy's own key)
/// and why. A warning lets the scenario load (the loader's warnings; only
/// start checks give them), else the scenario is refused.
struct StrategyProblem {
  std::string key;
  std::string reason;
  bool warning = false;
};

template <class Interface, class JetInterface = Interface>
class Registry {
 public:
  struct Entry {
    std::string name;
    std::string description;
    std::string origin = "built-in";  // or the plugin file that registered it
    std::vector<ParamInfo> params;
    std::function<std::unique_ptr<Interface>(const ParamValues&)> create;
    /// The strategy on Jets with the tuned options `seeds`; empty for a double-only strategy.
    std::function<std::unique_ptr<JetInterface>(const ParamValues&, const JetSeeds&)> create_jet;
    /// The strategy's own checks (empty: none).
    std::function<std::vector<StrategyProblem>(const ParamValues&, const StrategyCheckContext&)> check;
    /// A reference generator's checks of the start geometry against its set-up
    /// (empty: none); run by the loader after a successful set-up of a
    /// generator whose set-up is a property of the geometry (reactive, can fail).
    std::function<std::vector<StrategyProblem>(const ParamValues&, const StartCheckContext&)> check_start;

    bool templated() const { return static_cast<bool>(create_jet); }
  };

  /// Adds an entry; false (and nothing changed) when the name is taken.
  bool add(Entry entry) {
    std::string key = entry.name;
    return entries_.emplace(std::move(key), std::move(entry)).second;
  }

  /// Registers a double strategy class `Impl`.
  template <class Impl>
  bool add(std::string name, std::string description) {
    Entry e = base_entry<Impl>(std::move(name), std::move(description));
    e.create = [](const ParamValues& values) -> std::unique_ptr<Interface> {
      return std::make_unique<Impl>(Impl::param_table().build(values));
    };
    return add(std::move(e));
  }

  /// Registers a strategy written on the scalar template: Impl<double> for
  /// runs, Impl<Jet> for the tuner's derivatives.
  template <template <class> class Impl>
  bool add_templated(std::string name, std::string description) {
    Entry e = base_entry<Impl<double>>(std::move(name), std::move(description));
    e.create = [](const ParamValues& values) -> std::unique_ptr<Interface> {
      return std::make_unique<Impl<double>>(Impl<double>::param_table().build(values));
    };
    e.create_jet = [](const ParamValues& values, const JetSeeds& seeds) -> std::unique_ptr<JetInterface> {
      return std::make_unique<Impl<Jet>>(Impl<Jet>::param_table().build(values, seeds));
    };
    return add(std::move(e));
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
  template <class Impl>
  static Entry base_entry(std::string name, std::string description) {
    Entry e;
    e.name = std::move(name);
    e.description = std::move(description);
    e.params = Impl::param_table().infos();
    if constexpr (requires(const typename Impl::Options& o, const StrategyCheckContext& c,
                           std::vector<StrategyProblem>* p) { Impl::check(o, c, p); }) {
      e.check = [](const ParamValues& values, const StrategyCheckContext& context) {
        std::vector<StrategyProblem> problems;
        Impl::check(Impl::param_table().build(values), context, &problems);
        return problems;
      };
    }
    if constexpr (requires(const typename Impl::Options& o, const StartCheckContext& c,
                           std::vector<StrategyProblem>* p) { Impl::check_start(o, c, p); }) {
      e.check_start = [](const ParamValues& values, const StartCheckContext& context) {
        std::vector<StrategyProblem> problems;
        Impl::check_start(Impl::param_table().build(values), context, &problems);
        return problems;
      };
    }
    return e;
  }
  std::map<std::string, Entry> entries_;
};

using ReferenceRegistry = Registry<ReferenceGenerator>;
using TrackerRegistry = Registry<TrackingController, TrackingController_<Jet>>;
using FormationRegistry = Registry<FormationController, FormationController_<Jet>>;
using FaultRegistry = Registry<FaultModel, FaultModel_<Jet>>;
using SafetyFilterRegistry = Registry<SafetyFilter, SafetyFilter_<Jet>>;

/// A named formation topology (the seed's Fig. 3) that expands into followers.
struct FormationPreset {
  std::string name;
  std::string description;
  std::string origin = "built-in";
  int num_robots = 3;
  std::vector<ParamInfo> params;  // set-points and gains the preset takes
  /// Followers for the given (validated, defaults filled) preset values; the
  /// laws' remaining options come from `laws`' declared defaults.
  std::function<std::vector<FollowerConfig>(const ParamValues&, const FormationRegistry& laws)> expand;
};

/// Every kind of strategy a scenario can name.
struct StrategyRegistry {
  ReferenceRegistry references;
  TrackerRegistry trackers;
  FormationRegistry formations;
  FaultRegistry faults;
  /// Per-robot safety filters (`safety_filter:` of a robot or of robot_defaults).
  SafetyFilterRegistry filters;
  std::map<std::string, FormationPreset> formation_presets;
  /// The formation law a follower falls back to when it loses a leader (a
  /// dropout): one leader, with a distance and a bearing constraint, whose
  /// options declare the roles kRoleDistanceSetpoint, kRoleBearingSetpoint,
  /// kRoleDistanceGain and kRoleBearingGain. Empty: such a follower stops.
  std::string dropout_fallback;
};

}  // namespace lcform
