// Reading and validating a tuning file. Every problem is collected (file,
// key, kind, reason, line) and thrown at once as a ScenarioError, like the
// scenario loader does, so `lcform tune` reports them all and writes nothing.
#include "lcform/tuning/tuning_spec.hpp"

#include <yaml-cpp/yaml.h>

#include "lcform/core/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace lcform::tuning {

const char* to_string(CostTerm term) {
  switch (term) {
    case CostTerm::tracking: return "tracking";
    case CostTerm::formation: return "formation";
    case CostTerm::effort: return "effort";
    case CostTerm::limit_violation: return "limit_violation";
    case CostTerm::clearance_barrier: return "clearance_barrier";
    case CostTerm::time_to_target: return "time_to_target";
    case CostTerm::trajectory_fit: return "trajectory_fit";
  }
  return "?";
}

double CostWeights::weight(CostTerm term) const {
  switch (term) {
    case CostTerm::tracking: return tracking;
    case CostTerm::formation: return formation;
    case CostTerm::effort: return effort;
    case CostTerm::limit_violation: return limit_violation;
    case CostTerm::clearance_barrier: return clearance_barrier;
    case CostTerm::time_to_target: return time_to_target;
    case CostTerm::trajectory_fit: return trajectory_fit;
  }
  return 0.0;
}

bool CostWeights::IsValid(std::string* error) const {
  double sum = 0.0;
  for (int t = 0; t < kNumCostTerms; ++t) {
    const double w = weight(static_cast<CostTerm>(t));
    if (!(w >= 0.0) || !std::isfinite(w)) {
      *error = std::string("weight of ") + to_string(static_cast<CostTerm>(t)) + " must be a finite number >= 0";
      return false;
    }
    sum += w;
  }
  if (!(sum > 0.0)) { *error = "every weight is 0: nothing to minimise"; return false; }
  if (!(safety_distance >= 0.0)) { *error = "safety_distance must be >= 0"; return false; }
  if (trajectory_fit > 0.0 && fit_set.empty()) {
    *error = "trajectory_fit needs `set:`, the overrides of the run to fit";
    return false;
  }
  return true;
}

std::string ParameterSpec::name() const {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

bool BackendOptions::IsValid(std::string* error) const {
  static const std::set<std::string> ceres_algorithms = {"levenberg_marquardt", "dogleg"};
  static const std::set<std::string> nlopt_algorithms = {"bobyqa", "sbplx", "cobyla", "crs2_lm", "isres", "direct_l"};
  if (type == "ceres") {
    if (!algorithm.empty() && !ceres_algorithms.count(algorithm)) {
      *error = "ceres algorithm must be levenberg_marquardt or dogleg, got '" + algorithm + "'";
      return false;
    }
  } else if (type == "nlopt") {
    if (!algorithm.empty() && !nlopt_algorithms.count(algorithm)) {
      *error = "nlopt algorithm must be bobyqa, sbplx, cobyla, crs2_lm, isres or direct_l, got '" + algorithm + "'";
      return false;
    }
  } else {
    *error = "type must be ceres or nlopt, got '" + type + "'";
    return false;
  }
  if (max_iterations < 1 || max_evaluations < 1) { *error = "max_iterations and max_evaluations must be >= 1"; return false; }
  if (!(polish_fraction >= 0.0 && polish_fraction < 1.0)) { *error = "polish_fraction must be in [0, 1)"; return false; }
  if (!(numeric_step > 0.0 && numeric_step < 0.1)) { *error = "numeric_step must be in (0, 0.1)"; return false; }
  if (threads < 0) { *error = "threads must be >= 0"; return false; }
  return true;
}

namespace {

/// The tuning file's reader: the one YAML reader of lcform (yaml_reader.hpp).
using Reader = YamlReader;

void read_int(Reader& r, const YAML::Node& map, const std::string& key, const char* name, int* out) {
  if (const YAML::Node n = map[name])
    if (const auto v = r.integer(n, child_key(key, name), Range::closed(-1e9, 1e9))) *out = static_cast<int>(*v);
}

void read_number(Reader& r, const YAML::Node& map, const std::string& key, const char* name, double* out) {
  r.optional_number(map, key, name, Range::any(), out);
}

/// A scenario file named by the tuning file: refused now (not a regular
/// file, too large, missing) rather than when the tuner reads it.
void check_scenario_file(Reader& r, const std::string& base_dir, const std::string& file, const std::string& key,
                         const YAML::Node& at) {
  const std::filesystem::path path =
      std::filesystem::path(file).is_absolute() ? std::filesystem::path(file) : std::filesystem::path(base_dir) / file;
  if (const std::string why = input_file_problem(path.string()); !why.empty())
    r.error(key, ErrorKind::io, "'" + path.lexically_normal().string() + "' " + why, at);
}

void read_family(Reader& r, const YAML::Node& n, const std::string& key, const std::string& base_dir, FamilySpec* f) {
  r.check_map(n, key, {"base", "seeds", "obstacle_offset", "start_offset", "start_heading_deg", "follower_offset",
                 "follower_heading_deg"});
  if (const YAML::Node b = n["base"]) {
    if (const auto t = r.text(b, key + ".base")) {
      f->base = *t;
      check_scenario_file(r, base_dir, *t, key + ".base", b);
    }
  } else r.error(key + ".base", ErrorKind::missing_key, "required: the scenario file the family perturbs", &n);
  const YAML::Node seeds = n["seeds"];
  if (!seeds) {
    r.error(key + ".seeds", ErrorKind::missing_key, "required: a list of seeds, one scenario each", &n);
  } else if (!seeds.IsSequence() || seeds.size() == 0) {
    r.error(key + ".seeds", ErrorKind::wrong_type, "expected a non-empty list of whole numbers", &seeds);
  } else if (r.check_sequence(seeds, key + ".seeds", 10000)) {  // each seed is a scenario run at every evaluation
    for (std::size_t i = 0; i < seeds.size(); ++i)
      if (const auto s = r.seed(seeds[i], key + ".seeds[" + std::to_string(i) + "]")) f->seeds.push_back(*s);
  }
  read_number(r, n, key, "obstacle_offset", &f->obstacle_offset);
  read_number(r, n, key, "start_offset", &f->start_offset);
  read_number(r, n, key, "start_heading_deg", &f->start_heading_deg);
  read_number(r, n, key, "follower_offset", &f->follower_offset);
  read_number(r, n, key, "follower_heading_deg", &f->follower_heading_deg);
  for (double v : {f->obstacle_offset, f->start_offset, f->start_heading_deg, f->follower_offset, f->follower_heading_deg})
    if (v < 0.0) r.error(key, ErrorKind::out_of_range, "offsets are half-widths of uniform ranges: must be >= 0", &n);
}

void read_set(Reader& r, const YAML::Node& n, const std::string& key, const std::string& base_dir, ScenarioSetSpec* s) {
  if (!n) { r.error(key, ErrorKind::missing_key, "required: {scenarios: [files]} or {family: {...}}"); return; }
  if (!r.check_map(n, key, {"scenarios", "family", "set"})) return;
  if (const YAML::Node files = n["scenarios"]) {
    if (!files.IsSequence()) r.error(key + ".scenarios", ErrorKind::wrong_type, "expected a list of scenario files", &files);
    else
      for (std::size_t i = 0; i < files.size(); ++i)
        if (const auto t = r.text(files[i], key + ".scenarios[" + std::to_string(i) + "]")) {
          s->files.push_back(*t);
          check_scenario_file(r, base_dir, *t, key + ".scenarios[" + std::to_string(i) + "]", files[i]);
        }
  }
  if (const YAML::Node fam = n["family"]) {
    s->family = FamilySpec{};
    read_family(r, fam, key + ".family", base_dir, &*s->family);
  }
  if (const YAML::Node set = n["set"]) s->set = r.overrides(set, key + ".set");
  if (s->empty()) r.error(key, ErrorKind::missing_key, "give scenarios: [files] or family: {base, seeds, ...}", &n);
}

void read_backend(Reader& r, const YAML::Node& n, BackendOptions* b) {
  if (!n) return;
  if (!r.check_map(n, "backend", {"type", "algorithm", "max_iterations", "max_evaluations", "function_tolerance",
                            "parameter_tolerance", "polish_fraction", "threads", "numeric_step", "constraints"}))
    return;
  if (const YAML::Node t = n["type"]) { if (const auto v = r.text(t, "backend.type")) b->type = *v; }
  if (const YAML::Node t = n["algorithm"]) { if (const auto v = r.text(t, "backend.algorithm")) b->algorithm = *v; }
  read_int(r, n, "backend", "max_iterations", &b->max_iterations);
  read_int(r, n, "backend", "max_evaluations", &b->max_evaluations);
  read_int(r, n, "backend", "threads", &b->threads);
  read_number(r, n, "backend", "function_tolerance", &b->function_tolerance);
  read_number(r, n, "backend", "parameter_tolerance", &b->parameter_tolerance);
  read_number(r, n, "backend", "polish_fraction", &b->polish_fraction);
  read_number(r, n, "backend", "numeric_step", &b->numeric_step);
  if (const YAML::Node cs = n["constraints"]) {
    if (!cs.IsSequence()) { r.error("backend.constraints", ErrorKind::wrong_type, "expected a list", &cs); return; }
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const std::string key = "backend.constraints[" + std::to_string(i) + "]";
      if (!r.check_map(cs[i], key, {"min_clearance", "max_wheel_speed"})) continue;
      ConstraintSpec c;
      if (cs[i]["min_clearance"]) {
        c.kind = ConstraintSpec::Kind::min_clearance;
        read_number(r, cs[i], key, "min_clearance", &c.bound);
      } else if (cs[i]["max_wheel_speed"]) {
        c.kind = ConstraintSpec::Kind::max_wheel_speed;
        read_number(r, cs[i], key, "max_wheel_speed", &c.bound);
      } else {
        r.error(key, ErrorKind::missing_key, "give min_clearance: metres or max_wheel_speed: m/s", cs[i]);
        continue;
      }
      b->constraints.push_back(c);
    }
  }
  std::string why;
  if (!b->IsValid(&why)) r.error("backend", ErrorKind::out_of_range, why, &n);
}

void read_cost(Reader& r, const YAML::Node& n, CostWeights* c) {
  if (!n) { r.error("cost", ErrorKind::missing_key, "required: the weights of the cost terms"); return; }
  if (!r.check_map(n, "cost", {"tracking", "formation", "effort", "limit_violation", "clearance_barrier", "safety_distance",
                         "time_to_target", "trajectory_fit", "scales"}))
    return;
  if (const YAML::Node sc = n["scales"]) {
    std::vector<std::string> terms;
    for (int t = 0; t < kNumCostTerms; ++t) terms.push_back(to_string(static_cast<CostTerm>(t)));
    if (r.check_map(sc, "cost.scales", terms)) {
      for (int t = 0; t < kNumCostTerms; ++t) {
        double v = 0.0;
        read_number(r, sc, "cost.scales", terms[static_cast<std::size_t>(t)].c_str(), &v);
        if (sc[terms[static_cast<std::size_t>(t)]] && !(v > 0.0))
          r.error("cost.scales." + terms[static_cast<std::size_t>(t)], ErrorKind::out_of_range,
                  "a scale must be > 0 (the term's unweighted value it is divided by)", &sc);
        c->scales[static_cast<std::size_t>(t)] = v;
      }
    }
  }
  read_number(r, n, "cost", "tracking", &c->tracking);
  read_number(r, n, "cost", "formation", &c->formation);
  read_number(r, n, "cost", "effort", &c->effort);
  read_number(r, n, "cost", "limit_violation", &c->limit_violation);
  read_number(r, n, "cost", "clearance_barrier", &c->clearance_barrier);
  read_number(r, n, "cost", "safety_distance", &c->safety_distance);
  read_number(r, n, "cost", "time_to_target", &c->time_to_target);
  if (const YAML::Node fit = n["trajectory_fit"]) {
    if (r.check_map(fit, "cost.trajectory_fit", {"weight", "set"})) {
      read_number(r, fit, "cost.trajectory_fit", "weight", &c->trajectory_fit);
      if (const YAML::Node s = fit["set"]) c->fit_set = r.overrides(s, "cost.trajectory_fit.set");
    }
  }
  std::string why;
  if (!c->IsValid(&why)) r.error("cost", ErrorKind::out_of_range, why, &n);
}

void read_parameters(Reader& r, const YAML::Node& n, std::vector<ParameterSpec>* out) {
  if (!n) { r.error("parameters", ErrorKind::missing_key, "required: a list of {key, min, max}"); return; }
  if (!n.IsSequence() || n.size() == 0) {
    r.error("parameters", ErrorKind::wrong_type, "expected a non-empty list of {key, min, max}", &n);
    return;
  }
  std::set<std::string> seen;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string key = "parameters[" + std::to_string(i) + "]";
    if (!r.check_map(n[i], key, {"key", "keys", "min", "max", "initial"})) continue;
    ParameterSpec p;
    bool ok = true;
    // One key, or several that take the one tuned value (keys: [a, b]).
    std::vector<std::pair<std::string, YAML::Node>> given;
    if (n[i]["key"] && n[i]["keys"]) {
      r.error(key + ".keys", ErrorKind::infeasible, "give either key: or keys: [...]", n[i]);
      ok = false;
    } else if (const YAML::Node k = n[i]["key"]) {
      given.push_back({key + ".key", k});
    } else if (const YAML::Node ks = n[i]["keys"]) {
      if (!ks.IsSequence() || ks.size() == 0) {
        r.error(key + ".keys", ErrorKind::wrong_type, "expected a non-empty list of key paths", ks);
        ok = false;
      } else {
        for (std::size_t j = 0; j < ks.size(); ++j) given.push_back({key + ".keys[" + std::to_string(j) + "]", ks[j]});
      }
    } else {
      r.error(key + ".key", ErrorKind::missing_key, "required: the key path, as --set takes it (or keys: [...])", n[i]);
      ok = false;
    }
    for (const auto& [kkey, k] : given) {
      if (const auto t = r.text(k, kkey)) {
        try {
          parse_override(*t + "=0");
        } catch (const ScenarioError& e) {
          r.error(kkey, ErrorKind::syntax, e.issues().front().reason, &k);
          ok = false;
        }
        if (!seen.insert(*t).second) r.error(kkey, ErrorKind::infeasible, "'" + *t + "' is tuned twice", &k);
        p.keys.push_back(*t);
      } else {
        ok = false;
      }
    }
    for (const char* bound : {"min", "max"}) {
      if (!n[i][bound]) { r.error(key + "." + bound, ErrorKind::missing_key, "required: every parameter needs bounds", n[i]); ok = false; }
    }
    read_number(r, n[i], key, "min", &p.min);
    read_number(r, n[i], key, "max", &p.max);
    if (const YAML::Node v = n[i]["initial"]) p.initial = r.number(v, key + ".initial", Range::any());
    if (ok && !(p.min < p.max)) r.error(key, ErrorKind::out_of_range, "min must be < max", n[i]);
    if (ok && p.initial && !(*p.initial >= p.min && *p.initial <= p.max))
      r.error(key + ".initial", ErrorKind::out_of_range, "the initial value lies outside [min, max]", n[i]);
    out->push_back(p);
  }
}

}  // namespace

namespace {

TuningSpec read_tuning(const std::string& text, const std::string& file_name, const std::string& base_dir,
                       const std::vector<Override>& overrides) {
  YAML::Node root = parse_yaml(text, file_name);
  apply_overrides(root, overrides, file_name);
  std::set<std::string> overridden;
  for (const Override& o : overrides) overridden.insert(o.path);
  Reader r(file_name, overridden);
  TuningSpec spec;
  spec.source = file_name;
  spec.base_dir = base_dir;
  // `plugins:` is read by the program before the file (lcform::experiments::declared_plugins).
  if (!r.check_map(root, "", {"name", "seed", "horizon_tail", "backend", "parameters", "train", "test", "cost", "multi_start",
                        "noise_seeds", "warn_worse", "plugins"}))
    throw ScenarioError(r.issues());
  read_int(r, root, "", "multi_start", &spec.multi_start);
  if (spec.multi_start < 1 || spec.multi_start > 10000)
    r.error("multi_start", ErrorKind::out_of_range, "must be a whole number in [1, 10000], got " + std::to_string(spec.multi_start));
  read_int(r, root, "", "noise_seeds", &spec.noise_seeds);
  if (spec.noise_seeds < 1 || spec.noise_seeds > 1000)
    r.error("noise_seeds", ErrorKind::out_of_range, "must be a whole number in [1, 1000], got " + std::to_string(spec.noise_seeds));
  read_number(r, root, "", "warn_worse", &spec.warn_worse);
  if (!(spec.warn_worse >= 0.0)) r.error("warn_worse", ErrorKind::out_of_range, "must be >= 0 (a share: 0.1 is 10 %)");
  if (const YAML::Node n = root["name"]) { if (const auto t = r.path_name(n, "name")) spec.name = *t; }
  if (const YAML::Node n = root["seed"]) { if (const auto s = r.seed(n, "seed")) spec.seed = *s; }
  read_number(r, root, "", "horizon_tail", &spec.horizon_tail);
  if (!(spec.horizon_tail >= 0.0)) r.error("horizon_tail", ErrorKind::out_of_range, "must be >= 0 [s]");
  read_backend(r, root["backend"], &spec.backend);
  read_parameters(r, root["parameters"], &spec.parameters);
  read_set(r, root["train"], "train", base_dir, &spec.train);
  read_set(r, root["test"], "test", base_dir, &spec.test);
  read_cost(r, root["cost"], &spec.cost);
  if (!r.issues().empty()) throw ScenarioError(r.issues());
  return spec;
}

}  // namespace

TuningSpec load_tuning_text(const std::string& text, const std::string& file_name, const std::string& base_dir,
                            const std::vector<Override>& overrides) {
  try {
    return read_tuning(text, file_name, base_dir, overrides);
  } catch (const YAML::Exception& e) {
    // A subscript or conversion on a tree of an unforeseen shape: still a problem of the file.
    ScenarioIssue issue{file_name, "", ErrorKind::wrong_type, "unexpected YAML structure: " + e.msg, -1, -1};
    if (!e.mark.is_null()) {
      issue.line = e.mark.line + 1;
      issue.column = e.mark.column + 1;
    }
    throw ScenarioError({issue});
  }
}

TuningSpec load_tuning_file(const std::string& path, const std::vector<Override>& overrides) {
  const std::string text = read_input_file(path);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return load_tuning_text(text, path, dir.empty() ? "." : dir, overrides);
}

}  // namespace lcform::tuning
