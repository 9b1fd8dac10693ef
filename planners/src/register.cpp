// Registers the reference generators of lcform_planners by their scenario `type:` names.
#include "lcform/planners/register.hpp"

#include <memory>
#include <string>
#include <utility>

#include "lcform/planners/analytic_references.hpp"
#include "lcform/planners/limit_cycle_generator.hpp"
#include "lcform/planners/ompl_path_generator.hpp"
#include "lcform/planners/potential_field_generator.hpp"

namespace lcform::planners {

namespace {
// One type per OMPL planner: the parameter table has no text values, so the
// planner is chosen by the type name and the options are shared.
void add_ompl(StrategyRegistry& registry, const std::string& type, OmplPlanner planner, const std::string& what) {
  Registry<ReferenceGenerator>::Entry e;
  e.name = type;
  e.description = "path planned with OMPL " + what + " in R^2 on the FCL world, rounded, constant speed";
  e.params = OmplPathGenerator::param_table().infos();
  e.create = [planner](const ParamValues& values) -> std::unique_ptr<ReferenceGenerator> {
    OmplPathGenerator::Options o = OmplPathGenerator::param_table().build(values);
    o.planner = planner;
    return std::make_unique<OmplPathGenerator>(o);
  };
  registry.references.add(std::move(e));
}
}  // namespace

void register_strategies(StrategyRegistry& registry) {
  registry.references.add<LimitCycleGenerator>(
      "limit_cycle", "the paper's limit-cycle field round the nearest disturbing obstacle (Kim & Kim 2003)");
  registry.references.add<LineReference>("line", "straight line from the leader's start at constant speed");
  registry.references.add<CircleReference>("circle", "circle tangent to the leader's start heading");
  registry.references.add<FigureEightReference>("figure_eight",
                                                "Gerono figure eight from the leader's start pose");
  registry.references.add<WaypointsReference>(
      "waypoints", "polyline through points with corners rounded by arcs, constant speed");
  registry.references.add<PotentialFieldGenerator>(
      "potential_field", "Khatib's attractive/repulsive potential field; ends as stuck in a local minimum");
  add_ompl(registry, "ompl_path", OmplPlanner::rrt_connect, "RRTConnect (as ompl_rrt_connect)");
  add_ompl(registry, "ompl_rrt_connect", OmplPlanner::rrt_connect, "RRTConnect");
  add_ompl(registry, "ompl_rrt_star", OmplPlanner::rrt_star, "RRT*");
  add_ompl(registry, "ompl_prm_star", OmplPlanner::prm_star, "PRM*");
  add_ompl(registry, "ompl_lazy_prm_star", OmplPlanner::lazy_prm_star, "LazyPRM*");
  add_ompl(registry, "ompl_bit_star", OmplPlanner::bit_star, "BIT*");
}

}  // namespace lcform::planners
