// Strategy shell "consensus": the displacement-based consensus law through
// the head point (consensus_law.hpp; docs/equations.md section 16), whose
// "leaders" are its neighbours in the formation graph, any robots of its
// team, cycles allowed: it reads only their poses from the step's snapshot
// (FormationSpecs::needs_leader_commands = false). It is given its team
// leader's state too (the leader's heading, sensed as every pose is, for the
// leader frame; its applied command, heard as every command is, for the
// feed-forward). Written on the scalar T (double for runs, Jet for the tuner).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "lcform/core/formation_controller.hpp"
#include "lcform/core/params.hpp"
#include "lcform/core/registry.hpp"
#include "lcform/controllers/consensus_law.hpp"

namespace lcform::controllers {

template <class T>
class ConsensusController_ final : public FormationController_<T> {
 public:
  struct Options {
    T k = T(1.0);  // [1/s] consensus gain: the Laplacian's mode lambda decays at k lambda
    // [m] desired displacement of this follower's head point from each
    // neighbour's (p_i - p_j), in the frame, one per entry of `leaders`.
    std::vector<Vec2> offsets = {Vec2{-0.2, 0.0}};
    std::string frame = "world";  // world | leader (the team leader's heading)
    bool feedforward = true;      // add the team leader's head-point velocity
    double d_min = 1e-3;          // [m]
    double v_bound = 0.5;         // [m/s]
    double omega_bound = 5.0;     // [rad/s]
  };

  static const ParamTable<Options>& param_table();
  /// The sampled loop e_{n+1} = (I - k dt L) e_n is stable for every graph
  /// when k dt deg(i) <= 1 for every follower (Gershgorin: every eigenvalue of
  /// k dt L then lies in the disc about k dt deg(i) of radius k dt deg(i)).
  static void check(const Options& o, const StrategyCheckContext& context, std::vector<StrategyProblem>* problems);

  explicit ConsensusController_(Options options);

  FormationSpecs specs() const override { return FormationSpecs{false, true}; }
  /// One per offset (at least one: an empty list is the check's to refuse, at its key).
  int num_leaders() const override { return offsets_.empty() ? 1 : static_cast<int>(offsets_.size()); }
  int num_constraints() const override { return 2 * static_cast<int>(offsets_.size()); }
  /// 2 s: dx to neighbour s, 2 s + 1: dy to neighbour s.
  ConstraintInfo constraint(int index) const override {
    return ConstraintInfo{index % 2 == 0 ? ConstraintKind::displacement_x : ConstraintKind::displacement_y, index / 2};
  }
  void setup(const FollowerGeometry& geometry) override { d_ = T(geometry.head_offset); }
  FormationOutput_<T> command(const Pose_<T>& self, std::span<const LeaderState_<T>> leaders,
                              std::span<ConstraintSample_<T>> constraints) override;
  /// The head at the first neighbour's head plus its offset (in the leader
  /// frame rotated by the first neighbour's heading); `mirror` is ignored.
  std::optional<Pose> place_on_setpoints(std::span<const Pose> leaders, double theta, bool mirror) const override;
  /// Constraint 2 j: offsets[j].x, 2 j + 1: offsets[j].y [m] (the option
  /// `offsets` declares kRoleDisplacementSetpoint): a formation schedule moves
  /// the offsets during a run (docs/equations.md section 17.7). No allocation.
  bool set_setpoint(int index, double value) override {
    if (index < 0 || index >= 2 * static_cast<int>(offsets_.size())) return false;
    Vec2& r = offsets_[static_cast<std::size_t>(index / 2)];
    (index % 2 == 0 ? r.x : r.y) = value;
    return true;
  }

  const ConsensusLaw_<T>& law() const { return law_; }

 private:
  ConsensusLaw_<T> law_;
  std::vector<Vec2> offsets_;
  T d_ = T(FollowerGeometry{}.head_offset);  // [m], until setup gives the robot's own
};
using ConsensusController = ConsensusController_<double>;

extern template class ConsensusController_<double>;
extern template class ConsensusController_<Jet>;

}  // namespace lcform::controllers
