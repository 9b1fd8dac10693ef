// Strategy shell "separation_separation": a follower keeps its distances to
// two leaders (the l-l law, equations.md sections 3-4, seed eq. 7-11).
//
// The law is the pure function separation_separation_command in
// formation_laws.hpp; this class holds the options, binds the law to the
// FormationController interface and reports the two constraints.
#pragma once

#include <optional>
#include <span>

#include "lcform/core/formation_controller.hpp"
#include "lcform/core/params.hpp"
#include "lcform/controllers/formation_laws.hpp"

namespace lcform::controllers {

class SeparationSeparationController final : public FormationController {
 public:
  struct Options {
    double l_a = 0.2;    // [m] distance set-point to the first leader of the follower's list
    double l_b = 0.2;    // [m] distance set-point to the second leader
    double k_a = 2.0;    // [1/s] decay rate of the error to the first leader
    double k_b = 2.0;    // [1/s] decay rate of the error to the second leader
    // Singularity handling, see SingularityGuard.
    double l_min = 1e-3;       // [m]
    double d_min = 1e-3;       // [m]
    double det_min = 0.05;     // [-]
    double damping = 0.05;     // [-]
    double v_bound = 0.5;      // [m/s]
    double omega_bound = 5.0;  // [rad/s]
  };

  static const ParamTable<Options>& param_table();

  explicit SeparationSeparationController(Options options);

  int num_leaders() const override { return 2; }
  int num_constraints() const override { return 2; }
  /// 0: distance to leader slot 0, 1: distance to leader slot 1.
  ConstraintInfo constraint(int index) const override;
  void setup(const FollowerGeometry& geometry) override;
  FormationOutput command(const Pose& self, std::span<const LeaderState> leaders,
                          std::span<ConstraintSample> constraints) override;
  /// The head on the intersection of the two set-point circles about the
  /// leaders' centres: mirror = false the one LEFT of the directed line from
  /// leader 0 to leader 1, mirror = true the one to its right
  /// (place_separation_separation). Empty when the circles do not meet.
  std::optional<Pose> place_on_setpoints(std::span<const Pose> leaders, double theta,
                                         bool mirror) const override;

  const SeparationSeparationLaw& law() const { return law_; }
  double head_offset() const { return d_; }

 private:
  SeparationSeparationLaw law_;
  double d_ = FollowerGeometry{}.head_offset;  // [m], until setup gives the robot's own
};

}  // namespace lcform::controllers
