// The scenarios of a training or test set: files, or a family of one base
// scenario perturbed by seeded random offsets. The offsets come from
// SplitMix64 and a 53-bit uniform, not <random>'s distributions, whose
// results the standard leaves to the library: the same seed gives the same
// scenarios everywhere.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lcform/core/scenario_io.hpp"
#include "lcform/tuning/tuning_problem.hpp"

namespace lcform::tuning {

namespace {

struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [-half_width, half_width].
  double symmetric(double half_width) {
    const double u = static_cast<double>(next() >> 11) * 0x1.0p-53;
    return half_width * (2.0 * u - 1.0);
  }
};

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

YAML::Node flow_list(std::initializer_list<double> values) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double v : values) n.push_back(number_text(v));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

std::string read_file(const std::string& path, const std::string& set_key, const std::string& tuning_file) {
  std::ifstream in(path);
  if (!in)
    throw ScenarioError({ScenarioIssue{tuning_file, set_key, ErrorKind::io, "cannot open scenario file " + path, -1, -1}});
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string resolve_path(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  return p.is_absolute() ? file : (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

/// Rethrows a scenario's errors under the tuning file's key, keeping each reason.
[[noreturn]] void rethrow_under(const ScenarioError& e, const std::string& tuning_file, const std::string& key,
                                const std::string& what) {
  std::vector<ScenarioIssue> issues;
  for (const ScenarioIssue& i : e.issues())
    issues.push_back({tuning_file, key, i.kind, what + ": " + i.message(), -1, -1});
  throw ScenarioError(issues);
}

ScenarioMember family_member(const FamilySpec& f, const std::string& path, const std::string& text,
                             const std::vector<Override>& set, std::uint64_t seed, const std::string& key,
                             const TuningSpec& spec, const StrategyRegistry& registry) {
  const std::string label = std::filesystem::path(path).filename().string() + "#seed=" + std::to_string(seed);
  YAML::Node root = YAML::Load(text);
  apply_overrides(root, set, path);
  const Scenario base = load_scenario_text(YAML::Dump(root), path, registry);
  SplitMix64 rng{seed};
  // Obstacles: each centre (or each polygon's vertices) moved by one offset.
  YAML::Node obstacles = root["world"]["obstacles"];
  for (std::size_t i = 0; obstacles && i < base.world.obstacles.size(); ++i) {
    const double dx = rng.symmetric(f.obstacle_offset), dy = rng.symmetric(f.obstacle_offset);
    YAML::Node o = obstacles[i];
    const Shape& shape = base.world.obstacles[i].shape;
    if (const auto* c = std::get_if<Circle>(&shape)) o["center"] = flow_list({c->center.x + dx, c->center.y + dy});
    else if (const auto* b = std::get_if<Box>(&shape)) o["center"] = flow_list({b->center.x + dx, b->center.y + dy});
    else {
      YAML::Node pts(YAML::NodeType::Sequence);
      for (const Vec2& v : std::get<ConvexPolygon>(shape).vertices) pts.push_back(flow_list({v.x + dx, v.y + dy}));
      o["points"] = pts;
    }
  }
  // The leader's start.
  YAML::Node robots = root["robots"];
  const Pose& p0 = base.robots[0].initial_pose;
  const double lx = rng.symmetric(f.start_offset), ly = rng.symmetric(f.start_offset);
  const double lt = deg_to_rad(rng.symmetric(f.start_heading_deg));
  robots[0].remove("pose_deg");
  robots[0]["pose"] = flow_list({p0.x + lx, p0.y + ly, wrap_angle(p0.theta + lt)});
  // Followers: where their set-points put them about the moved leader, then off them.
  std::string moved_text = YAML::Dump(root);
  Scenario moved;
  try {
    moved = load_scenario_text(moved_text, label, registry);
  } catch (const ScenarioError& e) {
    rethrow_under(e, spec.source, key, label);
  }
  for (std::size_t j = 1; j < moved.robots.size(); ++j) {
    const Pose& q = moved.robots[j].initial_pose;
    const double fx = rng.symmetric(f.follower_offset), fy = rng.symmetric(f.follower_offset);
    const double ft = deg_to_rad(rng.symmetric(f.follower_heading_deg));
    robots[j].remove("pose_deg");
    robots[j].remove("mirror");
    robots[j]["pose"] = flow_list({q.x + fx, q.y + fy, wrap_angle(q.theta + ft)});
  }
  ScenarioMember m;
  m.label = label;
  m.file_name = label;
  m.text = YAML::Dump(root);
  try {
    load_scenario_text(m.text, label, registry);
  } catch (const ScenarioError& e) {
    rethrow_under(e, spec.source, key, label + " (the offsets made it infeasible; lower them or pick other seeds)");
  }
  return m;
}

}  // namespace

std::vector<ScenarioMember> build_members(const ScenarioSetSpec& set, const std::string& key, const TuningSpec& spec,
                                          const StrategyRegistry& registry) {
  std::vector<ScenarioMember> out;
  for (std::size_t i = 0; i < set.files.size(); ++i) {
    const std::string path = resolve_path(spec.base_dir, set.files[i]);
    const std::string k = key + ".scenarios[" + std::to_string(i) + "]";
    ScenarioMember m{std::filesystem::path(path).filename().string(), path, read_file(path, k, spec.source), set.set};
    try {
      LoadOptions o;
      o.overrides = m.overrides;
      load_scenario_text(m.text, path, registry, o);
    } catch (const ScenarioError& e) {
      rethrow_under(e, spec.source, k, path);
    }
    out.push_back(std::move(m));
  }
  if (set.family) {
    const FamilySpec& f = *set.family;
    const std::string path = resolve_path(spec.base_dir, f.base);
    const std::string text = read_file(path, key + ".family.base", spec.source);
    try {
      load_scenario_text(text, path, registry, LoadOptions{set.set, std::nullopt});
    } catch (const ScenarioError& e) {
      rethrow_under(e, spec.source, key + ".family.base", path);
    }
    for (std::uint64_t seed : f.seeds) out.push_back(family_member(f, path, text, set.set, seed, key + ".family", spec, registry));
  }
  return out;
}

}  // namespace lcform::tuning
