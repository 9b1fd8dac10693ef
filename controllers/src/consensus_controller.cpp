// Strategy shell "consensus" (docs/equations.md section 16): options, the
// frame and feed-forward from the team leader, the call of the pure law and
// the report of its dx, dy constraints.
#include "lcform/controllers/consensus_controller.hpp"

#include <cmath>
#include <cstdio>

#include "lcform/controllers/formation_placement.hpp"

namespace lcform::controllers {

template <class T>
const ParamTable<typename ConsensusController_<T>::Options>& ConsensusController_<T>::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.tunable("k", &Options::k, "1/s",
              "consensus gain: each mode of the graph's Laplacian (eigenvalue lambda) decays as exp(-k lambda t)",
              Range::positive())
        .points("offsets", &Options::offsets, "m",
                "desired displacement [dx, dy] of this follower's head point from each neighbour's head point "
                "(p_self - p_neighbour) in the frame, one per entry of `leaders`, in its order",
                kRoleDisplacementSetpoint)  // constraints 2j, 2j + 1 (dx, dy): a schedule moves them
        .choice("frame", &Options::frame, {"world", "leader"},
                "frame of the offsets: world, or leader (rotated by the team leader's sensed heading)")
        .flag("feedforward", &Options::feedforward, "add the team leader's head-point velocity (its heard command)")
        .real("d_min", &Options::d_min, "m",
              "head offset below which omega = (d omega) / d is not formed; such a step is singular", Range::positive())
        .real("v_bound", &Options::v_bound, "m/s", "bound on |v| of a singular step", Range::positive())
        .real("omega_bound", &Options::omega_bound, "rad/s", "bound on |omega| of a singular step", Range::positive());
    return t;
  }();
  return table;
}

template <class T>
void ConsensusController_<T>::check(const Options& o, const StrategyCheckContext& context,
                                    std::vector<StrategyProblem>* problems) {
  const double k = value_of(o.k);
  const double degree = static_cast<double>(o.offsets.size());
  if (o.offsets.empty()) {
    problems->push_back({"offsets", "needs one offset per neighbour (at least one)"});
  } else if (k * context.dt * degree > 1.0) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "k dt deg = %.4g * %.4g s * %d = %.4g > 1: the sampled consensus loop (I - k dt L) may oscillate or "
                  "diverge; lower k or dt (k <= %.4g 1/s)",
                  k, context.dt, static_cast<int>(o.offsets.size()), k * context.dt * degree,
                  1.0 / (context.dt * degree));
    problems->push_back({"k", buf});
  }
}

template <class T>
ConsensusController_<T>::ConsensusController_(Options options) : offsets_(std::move(options.offsets)) {
  law_.k = options.k;
  law_.leader_frame = options.frame == "leader";
  law_.feedforward = options.feedforward;
  law_.d_min = options.d_min;
  law_.v_bound = options.v_bound;
  law_.omega_bound = options.omega_bound;
}

template <class T>
FormationOutput_<T> ConsensusController_<T>::command(const Pose_<T>& self, std::span<const LeaderState_<T>> leaders,
                                                     std::span<ConstraintSample_<T>> constraints) {
  using std::cos;
  using std::sin;
  const std::size_t m = offsets_.size();
  if (leaders.empty() || m == 0) {
    // Misuse by the caller; stand still rather than read past the span.
    for (std::size_t c = 0; c < constraints.size(); ++c)
      constraints[c] = {T(0.0), T(c < 2 * m ? (c % 2 == 0 ? offsets_[c / 2].x : offsets_[c / 2].y) : 0.0)};
    return {Twist_<T>{}, true};
  }
  const std::size_t given = leaders.size() < m ? leaders.size() : m;
  // The team leader, where the simulator gives it (one entry after the neighbours).
  const LeaderState_<T>* team = leaders.size() > m ? &leaders[m] : nullptr;
  FrameRotation_<T> frame;
  if (law_.leader_frame) {
    const T phi = team != nullptr ? team->pose.theta : leaders[0].pose.theta;
    frame.c = cos(phi);
    frame.s = sin(phi);
  }
  Planar_<T> ff;
  if (law_.feedforward && team != nullptr) ff = head_velocity(team->pose, team->applied, d_);
  const std::span<const LeaderState_<T>> neighbours = leaders.first(given);
  const ConsensusResult_<T> r =
      consensus_command(self, neighbours, std::span<const Vec2>(offsets_.data(), given), frame, ff, d_, law_);
  const Planar_<T> p = consensus_head(self, d_);
  for (std::size_t j = 0; j < m && 2 * j + 1 < constraints.size(); ++j) {
    Planar_<T> w;
    if (j < given) w = consensus_displacement(p, consensus_head(neighbours[j].pose, d_), frame);
    constraints[2 * j] = {w.x, T(offsets_[j].x)};
    constraints[2 * j + 1] = {w.y, T(offsets_[j].y)};
  }
  return {r.command, r.singular};
}

template <class T>
std::optional<Pose> ConsensusController_<T>::place_on_setpoints(std::span<const Pose> leaders, double theta,
                                                               bool /*mirror*/) const {
  if (leaders.empty() || offsets_.empty()) return std::nullopt;
  const double d = value_of(d_);
  const Pose& n = leaders[0];
  const double phi = law_.leader_frame ? n.theta : 0.0;
  const Vec2 r = offsets_[0];
  const Vec2 head{n.x + d * std::cos(n.theta) + std::cos(phi) * r.x - std::sin(phi) * r.y,
                  n.y + d * std::sin(n.theta) + std::sin(phi) * r.x + std::cos(phi) * r.y};
  return centre_behind_head(head, theta, d);
}

template class ConsensusController_<double>;
template class ConsensusController_<Jet>;

}  // namespace lcform::controllers
