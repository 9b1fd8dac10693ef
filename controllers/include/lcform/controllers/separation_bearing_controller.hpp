// Strategy shell "separation_bearing": a follower keeps distance l and
// bearing psi to one leader (the l-psi law, equations.md sections 3-4, seed eq. 7-11).
//
// The law is the pure function separation_bearing_command in
// formation_laws.hpp; this class holds the options, binds the law to the
// FormationController interface and reports the two constraints.
#pragma once

#include <optional>
#include <span>

#include "lcform/core/formation_controller.hpp"
#include "lcform/core/params.hpp"
#include "lcform/controllers/formation_laws.hpp"

namespace lcform::controllers {

class SeparationBearingController final : public FormationController {
 public:
  struct Options {
    double l = 0.2;        // [m] distance set-point, leader centre to follower head
    double psi = kPi;      // [rad] bearing set-point (file key psi_deg, in degrees):
                           // 180 deg = head straight behind the leader; the seed uses 260 deg
    double k_l = 2.0;      // [1/s] decay rate of the distance error
    double k_psi = 2.0;    // [1/s] decay rate of the bearing error
    // Singularity handling, see SingularityGuard.
    double l_min = 1e-3;       // [m]
    double d_min = 1e-3;       // [m]
    double det_min = 0.05;     // [-]
    double damping = 0.05;     // [-]
    double v_bound = 0.5;      // [m/s]
    double omega_bound = 5.0;  // [rad/s]
  };

  static const ParamTable<Options>& param_table();

  explicit SeparationBearingController(Options options);

  int num_leaders() const override { return 1; }
  int num_constraints() const override { return 2; }
  /// 0: distance to leader slot 0, 1: bearing to leader slot 0.
  ConstraintInfo constraint(int index) const override;
  void setup(const FollowerGeometry& geometry) override;
  FormationOutput command(const Pose& self, std::span<const LeaderState> leaders,
                          std::span<ConstraintSample> constraints) override;
  /// One solution only: `mirror` is ignored.
  std::optional<Pose> place_on_setpoints(std::span<const Pose> leaders, double theta,
                                         bool mirror) const override;

  const SeparationBearingLaw& law() const { return law_; }
  double head_offset() const { return d_; }

 private:
  SeparationBearingLaw law_;
  double d_ = FollowerGeometry{}.head_offset;  // [m], until setup gives the robot's own
};

}  // namespace lcform::controllers
