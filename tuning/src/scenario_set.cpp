// The scenarios of a training or test set: files, or a family of one base
// scenario perturbed by seeded random offsets (perturbed_scenario_yaml in
// core/scenario_family.hpp, the generator compare's `perturbed` family uses).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lcform/core/scenario_family.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/tuning/tuning_problem.hpp"

namespace lcform::tuning {

namespace {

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
  // The one perturbed-scenario generator (core/scenario_family.hpp), as compare's `perturbed` family.
  const ScenarioPerturbation offsets{f.obstacle_offset, f.start_offset, f.start_heading_deg, f.follower_offset,
                                     f.follower_heading_deg};
  ScenarioMember m;
  m.label = label;
  m.file_name = label;
  try {
    m.text = perturbed_scenario_yaml(text, path, set, offsets, seed, registry);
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
