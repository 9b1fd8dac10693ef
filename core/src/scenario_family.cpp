// The perturbed-scenario generator of scenario_family.hpp. It edits the YAML
// tree of the base (so every key the user wrote stays as written) and loads
// the scenario only to learn where the followers' set-points put them.
#include "lcform/core/scenario_family.hpp"
#include "lcform/core/exact_number.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <initializer_list>


namespace lcform {

namespace {

struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [-half_range, half_range].
  double symmetric(double half_range) {
    const double u = static_cast<double>(next() >> 11) * 0x1.0p-53;
    return half_range * (2.0 * u - 1.0);
  }
};


YAML::Node parse(const std::string& text, const std::string& file_name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError({ScenarioIssue{file_name, "", ErrorKind::syntax, e.msg, e.mark.line + 1, e.mark.column + 1}});
  }
}

}  // namespace

std::string perturbed_scenario_yaml(const std::string& base_yaml, const std::string& file_name,
                                    const std::vector<Override>& overrides, const ScenarioPerturbation& f,
                                    std::uint64_t seed, const StrategyRegistry& registry, const LoadOptions& load) {
  LoadOptions plain = load;
  plain.overrides.clear();
  YAML::Node root = parse(base_yaml, file_name);
  apply_overrides(root, overrides, file_name);
  const Scenario base = load_scenario_text(YAML::Dump(root), file_name, registry, plain);
  SplitMix64 rng{seed};
  // Obstacles: each centre (or each polygon's vertices) moved by one offset.
  YAML::Node obstacles = root["world"]["obstacles"];
  for (std::size_t i = 0; obstacles && i < base.world.obstacles.size(); ++i) {
    const double dx = rng.symmetric(f.obstacle_offset), dy = rng.symmetric(f.obstacle_offset);
    YAML::Node o = obstacles[i];
    const Shape& shape = base.world.obstacles[i].shape;
    if (const auto* c = std::get_if<Circle>(&shape)) {
      o["center"] = exact_flow_list({c->center.x + dx, c->center.y + dy});
    } else if (const auto* b = std::get_if<Box>(&shape)) {
      o["center"] = exact_flow_list({b->center.x + dx, b->center.y + dy});
    } else {
      YAML::Node pts(YAML::NodeType::Sequence);
      for (const Vec2& v : std::get<ConvexPolygon>(shape).vertices) pts.push_back(exact_flow_list({v.x + dx, v.y + dy}));
      o["points"] = pts;
    }
  }
  // The leader's start.
  YAML::Node robots = root["robots"];
  const Pose& p0 = base.robots[0].initial_pose;
  const double lx = rng.symmetric(f.start_offset), ly = rng.symmetric(f.start_offset);
  const double lt = deg_to_rad(rng.symmetric(f.start_heading_deg));
  robots[0].remove("pose_deg");
  robots[0]["pose"] = exact_flow_list({p0.x + lx, p0.y + ly, wrap_angle(p0.theta + lt)});
  // Followers: where their set-points put them about the moved leader, then off them.
  const Scenario moved = load_scenario_text(YAML::Dump(root), file_name + "#seed=" + std::to_string(seed), registry, plain);
  for (std::size_t j = 1; j < moved.robots.size(); ++j) {
    const Pose& q = moved.robots[j].initial_pose;
    const double fx = rng.symmetric(f.follower_offset), fy = rng.symmetric(f.follower_offset);
    const double ft = deg_to_rad(rng.symmetric(f.follower_heading_deg));
    robots[j].remove("pose_deg");
    robots[j].remove("mirror");
    robots[j]["pose"] = exact_flow_list({q.x + fx, q.y + fy, wrap_angle(q.theta + ft)});
  }
  return YAML::Dump(root);
}

}  // namespace lcform
