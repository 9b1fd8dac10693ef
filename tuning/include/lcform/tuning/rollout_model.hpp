// What the tuner's rollout needs of a scenario, resolved once: the robots,
// the templated laws' gains and set-points, the obstacles for the clearance
// term, the leader's reference replayed from a double precomputation, and the
// layout of the residual vector (one block of residuals per cost term).
//
// The reference generators lcform ships do not look at the leader's pose
// (planners/limit_cycle_generator.hpp: "The reference does not look at the
// leader's measured pose"), so the reference of a run does not depend on any
// gain: it is computed once in double and replayed, for T = double and Jet.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lcform/controllers/formation_laws.hpp"
#include "lcform/controllers/kanayama_law.hpp"
#include "lcform/core/formation_controller.hpp"
#include "lcform/core/reference_generator.hpp"
#include "lcform/core/registry.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/tuning/tuning_spec.hpp"

namespace lcform::tuning {

/// The leader's reference at every step of the horizon, k = 0..steps.
struct PrecomputedReference {
  std::vector<Reference> at;      // at[k]: reference(t_k), t_k = k dt
  std::int64_t arrival_step = -1; // first k in mode `arrived`, -1 if never within the duration
  double path_length = 0.0;       // [m] travelled by the reference point up to arrival
  bool ok = true;                 // setup succeeded
  std::string message;            // why not
};

enum class LawKind { separation_bearing, separation_separation };

struct RobotModel {
  Pose start;
  double head_offset = 0.05;     // d [m]
  double radius = 0.05;          // [m]
  double half_separation = 0.05; // r [m]
  DriveLimits limits;
};

struct FollowerModel {
  int robot = -1;
  int leader_a = -1;
  int leader_b = -1;  // -1 for an l-psi follower
  LawKind kind = LawKind::separation_bearing;
  controllers::SeparationBearingLaw bearing;     // as the strategy built it (psi_d in rad)
  controllers::SeparationSeparationLaw distance;
};

/// One formation constraint, in the order of Simulator::constraint_labels().
struct ConstraintModel {
  int follower_robot = -1;
  int leader_robot = -1;
  ConstraintKind kind = ConstraintKind::distance;
  double scale = 1.0;  // bearing errors [rad] times the pair's distance set-point [m]: metres
};

/// A convex obstacle outline for the clearance term: a disc, or a polygon
/// (boxes are turned into their corners), counter-clockwise.
struct ClearanceShape {
  bool is_circle = true;
  Vec2 center;
  double radius = 0.0;
  std::vector<Vec2> vertices;
};

/// Where each cost term's residuals lie. Term-major: block t holds its
/// per-step residuals step after step (`per_step` of them per step).
struct ResidualLayout {
  struct Block {
    CostTerm term = CostTerm::tracking;
    int offset = 0;
    int per_step = 0;  // 0 for the single time-to-target residual
    int count = 0;
  };
  std::vector<Block> blocks;
  int total = 0;
  // Which limits get a residual, per robot: wheel, v, omega (finite limits only).
  std::vector<std::array<bool, 3>> limit_used;
  int limits_per_step = 0;
};

/// Which of the rollout's templated gains a tuned parameter drives (automatic
/// differentiation). follower = -1: the leader's Kanayama gain k1, k2, k3
/// (gain 0..2); else the follower's k_l, k_psi (l-psi) or k_a, k_b (l-l) (gain 0..1).
struct GainTarget {
  int follower = -1;
  int gain = 0;
};

struct RolloutModel {
  double dt = 0.01;
  Integrator integrator = Integrator::rk4;
  std::int64_t steps = 0;  // the fixed horizon: residuals at k = 0..steps-1, the final state at k = steps
  std::vector<RobotModel> robots;
  controllers::KanayamaGains tracking;
  std::vector<FollowerModel> followers;
  std::vector<ConstraintModel> constraints;
  std::vector<ClearanceShape> obstacles;
  std::optional<Vec2> target;
  double arrival_radius = 0.05;
  double nominal_speed = 0.2;   // [m/s] of the reference: extrapolates a time to target past the horizon
  PrecomputedReference reference;
  CostWeights weights;
  ResidualLayout layout;
  std::vector<std::vector<Pose>> fit_target;  // [k][robot]: poses the trajectory-fit term pulls towards
  bool templated = true;  // every strategy has a templated law here; else the Simulator evaluates (double)
};

/// The reference at t_k for k = 0..steps of `scenario` (as lcform::Simulator
/// sets it up). steps < 0: run until arrival or the scenario's duration.
PrecomputedReference precompute_reference(const Scenario& scenario, const StrategyRegistry& registry,
                                          std::int64_t steps);

/// The number of steps of the tuner's horizon for a scenario: until the
/// reference arrives, plus `tail` [s], capped at the scenario's duration.
std::int64_t horizon_steps(const Scenario& scenario, const PrecomputedReference& reference, double tail);

/// Builds the model of `scenario` for a horizon of `steps` steps. `layout_from`
/// (if given) fixes the residual layout, so that a scenario rebuilt with other
/// parameter values keeps the residual vector's shape.
RolloutModel build_rollout_model(const Scenario& scenario, const StrategyRegistry& registry,
                                 const CostWeights& weights, std::int64_t steps,
                                 const ResidualLayout* layout_from = nullptr);

/// The gains of `model` that `key` drives, found by loading `scenario_text`
/// with the key at two values and comparing the resolved scenarios. Empty if
/// the key changes anything else, or nothing the rollout can differentiate
/// (then the tuner differentiates it numerically).
std::vector<GainTarget> find_gain_targets(const std::string& scenario_text, const std::string& file_name,
                                          const std::vector<Override>& base_overrides, const std::string& key,
                                          double value_a, double value_b, const StrategyRegistry& registry);

/// The value of a gain target in the model (to read a parameter's initial value).
double gain_value(const RolloutModel& model, const GainTarget& target);

}  // namespace lcform::tuning
