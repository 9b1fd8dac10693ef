// Registers the reference generators of lcform_planners by their scenario `type:` names.
#include "lcform/planners/register.hpp"

#include "lcform/planners/analytic_references.hpp"
#include "lcform/planners/limit_cycle_generator.hpp"

namespace lcform::planners {

void register_strategies(StrategyRegistry& registry) {
  registry.references.add<LimitCycleGenerator>(
      "limit_cycle", "the paper's limit-cycle field round the nearest disturbing obstacle (Kim & Kim 2003)");
  registry.references.add<LineReference>("line", "straight line from the leader's start at constant speed");
  registry.references.add<CircleReference>("circle", "circle tangent to the leader's start heading");
  registry.references.add<FigureEightReference>("figure_eight",
                                                "Gerono figure eight from the leader's start pose");
  registry.references.add<WaypointsReference>(
      "waypoints", "polyline through points with corners rounded by arcs, constant speed");
}

}  // namespace lcform::planners
