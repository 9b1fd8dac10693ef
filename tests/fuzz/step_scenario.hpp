// The scenario builder of fuzz_step: turns the fuzzer's bytes into the YAML
// text of a scenario that is valid by construction as far as the builder can
// see (the loader judges the rest: what it refuses is skipped). The bytes are
// read as a stream of choices (ByteReader), so that a mutation changes one
// choice and libFuzzer's coverage guidance works on the scenario's structure,
// not on YAML syntax. Every strategy comes from the registry, each option is
// drawn within the Range / choices its ParamInfo declares (params.hpp), so a
// strategy added to the registry is fuzzed without a change here.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "lcform/core/divergence.hpp"
#include "lcform/core/registry.hpp"
#include "lcform/core/world.hpp"

namespace lcform::fuzz {

/// The fuzzer's bytes as bounded choices. Past the end every byte is 0: the
/// first alternative of every choice and `false` for every chance, so a short
/// input is a small scenario (all zeros: one robot, no obstacle, no fault).
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  /// Two bytes, the first the high one (read in turn: the operands of `|` are unsequenced).
  std::size_t word() {
    const std::size_t high = byte();
    return high << 8 | byte();
  }
  /// A whole number in [0, n), n >= 1 (one byte, two above 256 choices).
  std::size_t below(std::size_t n) {
    if (n <= 1) return 0;
    return (n <= 256 ? byte() : word()) % n;
  }
  /// True with probability in256 / 256 (false for a 0 byte).
  bool chance(int in256) { return byte() >= 256 - in256; }
  /// In [0, 1], 16 bits of resolution.
  double unit() { return static_cast<double>(word()) / 65535.0; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  /// Every byte read: lists end here (else their items past the end would
  /// all be alike, which no mutation asked for).
  bool exhausted() const { return pos_ >= size_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// A number as YAML (17 significant digits: the value the loader reads is the one drawn).
inline std::string yaml_number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}
inline std::string yaml_point(Vec2 p) { return "[" + yaml_number(p.x) + ", " + yaml_number(p.y) + "]"; }

/// An occupancy map for world.map (docs/maps.md): a binary PGM and its ROS map file.
struct MapFiles {
  std::string pgm;   // written as kMapImage beside the map file
  std::string yaml;  // written as kMapFile beside the scenario
};
inline constexpr const char* kMapFile = "fuzz_map.yaml";
inline constexpr const char* kMapImage = "fuzz_map.pgm";

/// What the builder made: the scenario's YAML, and its map if it has one.
struct BuiltScenario {
  std::string yaml;
  std::optional<MapFiles> map;
};

class StepScenarioBuilder {
 public:
  StepScenarioBuilder(ByteReader& in, const StrategyRegistry& registry) : in_(in), registry_(registry) {}

  BuiltScenario build() {
    BuiltScenario out;
    std::string& s = out.yaml;
    s += "name: fuzz_step\nseed: " + std::to_string(in_.word()) + "\n";
    s += simulation();
    // Teams (README "Moving obstacles, teams and safety filters"): one mostly, else 2 or 3 via `teams:`.
    const std::size_t num_teams = in_.chance(64) ? 2 + in_.below(2) : 1;
    const bool teams_form = num_teams > 1 || in_.chance(16);
    for (std::size_t k = 0; k < num_teams; ++k) {
      Team t;
      t.size = 1 + in_.below(k == 0 ? 6 : 3);
      t.origin = Vec2{0.0, 2.5 * static_cast<double>(k)};
      for (std::size_t i = 0; i < t.size; ++i) t.robots.push_back(static_cast<int>(robots_.size() + i));
      for (std::size_t i = 0; i < t.size; ++i) robots_.push_back("r" + std::to_string(robots_.size() + 1));
      if (!in_.chance(24)) {
        const double distance = in_.uniform(1.0, 8.0), bearing = in_.uniform(-1.0, 1.0);
        t.target = t.origin + distance * Vec2{std::cos(bearing), std::sin(bearing)};
      }
      teams_.push_back(t);
    }
    s += world(teams_form, &out.map);
    s += robot_defaults();
    const std::string leader = leader_map();
    s += "leader: " + leader + "\n";
    // The formation first: it decides which robots start on their set-points.
    if (!teams_form) {
      const std::string f = formation(teams_[0]), c = schedule(teams_[0]);
      s += "robots:\n" + robot_list(teams_[0], "  ");
      if (!f.empty()) s += "formation: " + f + "\n";
      if (!c.empty()) s += "formation_schedule: " + c + "\n";
    } else {
      s += "teams:\n";
      for (std::size_t k = 0; k < teams_.size(); ++k) {
        Team& t = teams_[k];
        const std::string f = formation(t), c = schedule(t);
        s += "  - name: t" + std::to_string(k + 1) + "\n    target: " + (t.target ? yaml_point(*t.target) : "null") + "\n";
        if (in_.chance(48)) s += "    arrival_radius: " + yaml_number(in_.uniform(0.01, 0.5)) + "\n";
        if (in_.chance(64)) s += "    leader: " + leader_map() + "\n";
        s += "    robots:\n" + robot_list(t, "      ");
        if (!f.empty()) s += "    formation: " + f + "\n";
        if (!c.empty()) s += "    formation_schedule: " + c + "\n";
      }
    }
    s += faults();
    return out;
  }

 private:
  /// A strategy's drawn options: complete values (defaults filled in) and
  /// the YAML of those drawn (the rest is left to the loader's defaults).
  struct Drawn {
    ParamValues values;
    std::string yaml;  // "key: value, key: value" (may be empty)
  };
  /// A follower's formation law as drawn.
  struct Law {
    const std::string* type = nullptr;
    const std::vector<ParamInfo>* params = nullptr;
    Drawn drawn;
    std::size_t leaders = 0;  // how many it takes
    bool poses_only = false;  // FormationSpecs::needs_leader_commands false
  };

  struct Team {
    std::size_t size = 1;
    Vec2 origin;                 // the leader's start [m]
    std::vector<int> robots;     // global indices, the leader first
    std::optional<Vec2> target;
    // Per follower (team-local index >= 1): its law now (the formation's, then a schedule's).
    std::map<std::size_t, Law> laws;
  };
  // --- numbers within a declared Range ---------------------------------------

  /// A number in `range` near `typical`: the typical value scaled, uniform in
  /// a finite window of the range, or one of its edges (an open end's nearest
  /// double inside it), so that gains, set-points and thresholds reach the
  /// extremes the declaration allows.
  double number(const Range& range, double typical, bool whole) {
    const double scale = 4.0 * std::max(1.0, std::abs(typical));
    const double lo = std::isfinite(range.min) ? range.min : typical - scale;
    double hi = std::isfinite(range.max) ? range.max : std::max(lo, typical) + scale;
    if (whole) hi = std::min(hi, lo + 64.0);  // counts: small ones matter (max_neighbours 1)
    double v = typical;
    switch (in_.below(8)) {
      case 6:
        v = range.min_open ? std::nextafter(lo, hi) : lo;
        break;
      case 7:
        v = range.max_open ? std::nextafter(hi, lo) : hi;
        break;
      case 4:
      case 5:
        v = lo + (hi - lo) * in_.unit();
        break;
      default:
        v = typical * std::exp2((static_cast<double>(in_.below(33)) - 16.0) / 4.0);
    }
    if (whole) v = std::round(v);
    return range.contains(v) ? v : typical;
  }

  // --- a strategy's options, from its ParamInfo -------------------------------

  /// A value of option `p` within its declaration, and its YAML.
  std::pair<ParamValue, std::string> draw(const ParamInfo& p) {
    const double typical = std::holds_alternative<double>(p.default_value) ? std::get<double>(p.default_value) : 1.0;
    switch (p.kind) {
      case ParamKind::real:
      case ParamKind::integer: {
        double v = number(p.range, typical, p.kind == ParamKind::integer);
        // The loader refuses a speed beyond the physical envelope (strategy_reader.cpp).
        if (p.unit == "m/s" && std::abs(v) > kDivergenceSpeed) v = typical;
        v = budget(p, v);
        return {v, yaml_number(v)};
      }
      case ParamKind::boolean: {
        const bool v = budget_flag(p, in_.chance(128));
        return {v, v ? "true" : "false"};
      }
      case ParamKind::point: {
        const Vec2 v = point(p);
        return {v, yaml_point(v)};
      }
      case ParamKind::point_list: {
        std::vector<Vec2> v(1 + in_.below(4));
        std::string y = "[";
        for (std::size_t i = 0; i < v.size(); ++i) {
          v[i] = point(p);
          y += (i ? ", " : "") + yaml_point(v[i]);
        }
        return {v, y + "]"};
      }
      case ParamKind::text: {
        std::string v = "x" + std::to_string(in_.below(4));
        if (!p.choices.empty()) v = p.choices[in_.below(p.choices.size())];
        if (p.robot_name) v = robots_[in_.below(robots_.size())];
        return {v, v};
      }
      case ParamKind::real_list: {
        const auto& d = std::get<std::vector<double>>(p.default_value);
        std::vector<double> v(p.list_size > 0 ? p.list_size : 1 + in_.below(4));
        std::string y = "[";
        for (std::size_t i = 0; i < v.size(); ++i) {
          v[i] = number(p.range, i < d.size() ? d[i] : 0.0, false);
          y += (i ? ", " : "") + yaml_number(v[i]);
        }
        return {v, y + "]"};
      }
      case ParamKind::records: {
        std::vector<ParamValues> items(in_.below(3));
        std::string y = "[";
        for (std::size_t i = 0; i < items.size(); ++i) {
          // A field without a usable default must be given (yaml_reader.cpp, records).
          const Drawn r = draw_all(p.fields, [](const ParamInfo& f) {
            return f.required || f.robot_name || (f.kind == ParamKind::text && f.choices.empty());
          });
          items[i] = r.values;
          y += std::string(i ? ", " : "") + "{" + r.yaml + "}";
        }
        return {make_records(std::move(items)), y + "]"};
      }
    }
    return {p.default_value, ""};
  }

  /// A point option: a displacement set-point is a formation's size, any other a place in the world.
  Vec2 point(const ParamInfo& p) {
    const double reach = (p.roles & kRoleDisplacementSetpoint) ? 0.6 : 8.0;
    return Vec2{in_.uniform(-reach, reach), in_.uniform(-reach, reach)};
  }

  // The run's cost, not its validity: the OMPL planners run in their
  // reproducible mode (the same seed plans the same path, which the
  // determinism check needs) with a budget of 200 to 1000 iterations (fewer seldom find a path, so
  // the run would not step at all)
  // (ompl_path_generator.hpp), so that an input is stepped in milliseconds.
  static double budget(const ParamInfo& p, double v) { return p.name == "iterations" ? std::clamp(v, 200.0, 1000.0) : v; }
  static bool budget_flag(const ParamInfo& p, bool v) { return p.name == "reproducible" ? true : v; }

  /// Every option of `params`: each drawn with probability 1/2 (always
  /// where `must` says so), the rest at its declared default. The OMPL
  /// budget options are always written, so that their defaults never apply.
  template <class Must>
  Drawn draw_all(const std::vector<ParamInfo>& params, Must must) {
    Drawn out;
    out.values = default_values(params);
    for (const ParamInfo& p : params) {
      const bool forced = p.name == "iterations" || p.name == "reproducible";
      if (!must(p) && !forced && !in_.chance(128)) continue;
      auto [value, yaml] = draw(p);
      out.values[p.name] = value;
      out.yaml += (out.yaml.empty() ? "" : ", ") + p.name + ": " + yaml;
    }
    return out;
  }
  Drawn draw_all(const std::vector<ParamInfo>& params) {
    return draw_all(params, [](const ParamInfo&) { return false; });
  }

  /// A registered strategy of `registry` (picked by the bytes) as `{type: NAME, options}`.
  template <class Entries>
  std::string strategy(const Entries& entries, Drawn* drawn = nullptr,
                       const typename Entries::mapped_type** chosen = nullptr) {
    auto it = entries.begin();
    std::advance(it, static_cast<std::ptrdiff_t>(in_.below(entries.size())));
    Drawn d = draw_all(it->second.params);
    const std::string y = "{type: " + it->first + (d.yaml.empty() ? "" : ", " + d.yaml) + "}";
    if (chosen) *chosen = &it->second;
    if (drawn) *drawn = std::move(d);
    return y;
  }

  // --- the scenario's sections -------------------------------------------------

  std::string simulation() {
    static const double kSteps[] = {0.005, 0.01, 0.02, 0.05, 0.1};
    dt_ = in_.chance(32) ? in_.uniform(1e-3, 0.2) : kSteps[in_.below(5)];
    // At most 200 steps (fuzz_step steps no more), so the run's end is reached too.
    duration_ = dt_ * static_cast<double>(1 + in_.below(200));
    std::string s = "simulation: {dt: " + yaml_number(dt_) + ", duration: " + yaml_number(duration_);
    s += std::string(", integrator: ") + (in_.chance(128) ? "rk4" : "exact");
    s += ", record_every: " + std::to_string(1 + in_.below(4));
    s += ", settling_time: " + yaml_number(duration_ * in_.unit());
    if (in_.chance(32)) s += ", string_stability_from: " + yaml_number(duration_ * in_.unit());
    s += std::string(", stop_on_collision: ") + (in_.chance(64) ? "true" : "false");
    s += std::string(", stop_at_target: ") + (in_.chance(192) ? "true" : "false");
    if (in_.chance(64)) {
      const double window = in_.chance(64) ? 0.0 : in_.uniform(dt_, 2.0 * duration_);
      s += ", stuck_window: " + yaml_number(window) + ", stuck_progress: " + yaml_number(in_.uniform(0.0, 0.2));
    }
    return s + "}\n";
  }

  /// Obstacles between the first team's start and its target (or ahead of it), some moving, and maybe a map.
  std::string world(bool teams_form, std::optional<MapFiles>* map) {
    const Team& first = teams_[0];
    const Vec2 goal = first.target.value_or(first.origin + Vec2{4.0, 0.0});
    std::string s = "world:\n";
    if (!teams_form) s += "  target: " + (first.target ? yaml_point(*first.target) : std::string("null")) + "\n";
    if (in_.chance(48)) s += "  arrival_radius: " + yaml_number(in_.uniform(0.005, 0.5)) + "\n";
    s += "  obstacles: [";
    const std::size_t count = in_.below(6);
    for (std::size_t k = 0; k < count && !in_.exhausted(); ++k) {
      const double f = in_.uniform(0.15, 1.0);
      const Vec2 at = first.origin + f * (goal - first.origin) + Vec2{in_.uniform(-1.0, 1.0), in_.uniform(-1.5, 1.5)};
      s += std::string(k ? ", " : "") + obstacle(at);
    }
    s += "]\n";
    if (in_.chance(24)) {
      *map = occupancy_map();
      s += std::string("  map: ") + kMapFile + "\n";
    }
    return s;
  }

  std::string obstacle(Vec2 at) {
    Obstacle o;
    std::string s;
    switch (in_.below(3)) {
      case 0: {
        const double r = in_.uniform(0.03, 0.5);
        o.shape = Circle{at, r};
        s = "{type: circle, center: " + yaml_point(at) + ", radius: " + yaml_number(r);
        break;
      }
      case 1: {
        const Vec2 size{in_.uniform(0.02, 1.2), in_.uniform(0.02, 1.2)};
        const double angle_deg = in_.uniform(-360.0, 360.0);
        o.shape = Box{at, size, angle_deg * kPi / 180.0};
        s = "{type: box, center: " + yaml_point(at) + ", size: " + yaml_point(size) + ", angle_deg: " + yaml_number(angle_deg);
        break;
      }
      default: {
        // Star-shaped about `at` with increasing angles: simple by construction, convex or concave.
        const std::size_t n = 3 + in_.below(6);
        std::vector<Vec2> points;
        s = "{type: polygon, points: [";
        for (std::size_t i = 0; i < n; ++i) {
          const double a = 2.0 * kPi * (static_cast<double>(i) + 0.8 * in_.unit()) / static_cast<double>(n);
          const double r = in_.uniform(0.05, 0.6);
          points.push_back(at + r * Vec2{std::cos(a), std::sin(a)});
          s += (i ? ", " : "") + yaml_point(points.back());
        }
        s += "]";
        o.shape = Polygon{points};
      }
    }
    if (in_.chance(64)) s += ", motion: " + motion(bounding_circle(o).center);
    return s + "}";
  }

  /// An obstacle's motion (motion.hpp), starting where the obstacle's reference point is.
  std::string motion(Vec2 start) {
    switch (in_.below(3)) {
      case 0:
        return "{type: constant_velocity, velocity: " + yaml_point({in_.uniform(-0.6, 0.6), in_.uniform(-0.6, 0.6)}) + "}";
      case 1: {
        const double speed = in_.uniform(0.01, 0.8);
        const bool loop = in_.chance(128);
        std::string s = "{type: waypoints, speed: " + yaml_number(speed) + ", loop: " + (loop ? "true" : "false") +
                        ", points: [" + yaml_point(start);
        for (std::size_t i = 0, n = 1 + in_.below(3); i < n; ++i)
          s += ", " + yaml_point(start + Vec2{in_.uniform(-2.0, 2.0), in_.uniform(-2.0, 2.0)});
        return s + "]}";
      }
      default: {
        const double r = in_.uniform(0.1, 1.5), phase = in_.uniform(-kPi, kPi);
        return "{type: circle, center: " + yaml_point(start - r * Vec2{std::cos(phase), std::sin(phase)}) +
               ", radius: " + yaml_number(r) + ", angular_speed: " + yaml_number(in_.uniform(-1.0, 1.0)) + "}";
      }
    }
  }

  /// A small map round or beside the start (its frame closes it: docs/maps.md), mostly free cells.
  MapFiles occupancy_map() {
    const std::size_t width = 1 + in_.below(16), height = 1 + in_.below(16);
    const double resolution = in_.uniform(0.1, 1.0);
    const Vec2 origin{in_.uniform(-4.0, 2.0), in_.uniform(-4.0, 2.0)};
    MapFiles files;
    files.pgm = "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
    for (std::size_t c = 0; c < width * height; ++c) {
      const std::uint8_t b = in_.byte();
      files.pgm += static_cast<char>(b < 200 ? 254 : b < 228 ? 0 : 205);  // free, occupied, unknown
    }
    files.yaml = std::string("image: ") + kMapImage + "\nresolution: " + yaml_number(resolution) + "\norigin: [" +
                 yaml_number(origin.x) + ", " + yaml_number(origin.y) + ", 0.0]\nnegate: 0\n";
    return files;
  }

  /// Any subset of the five drive limits (drive.hpp) [m/s, rad/s, m/s^2,
  /// rad/s^2, m/s], its size uniform in 0..5 (so none and all five are as
  /// likely as any other size; a uniform mask would give all five 1 in 32).
  std::string limits() {
    static const char* kNames[] = {"v_max", "omega_max", "accel_max", "angular_accel_max", "wheel_speed_max"};
    static const double kTypical[] = {0.5, 4.0, 2.0, 20.0, 0.6};
    std::vector<int> left = {0, 1, 2, 3, 4};
    unsigned mask = 0;
    for (std::size_t k = 0, size = in_.below(6); k < size; ++k) {
      const std::size_t pick = in_.below(left.size());
      mask |= 1u << left[pick];
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(pick));
    }
    std::string s;
    for (int i = 0; i < 5; ++i)
      if (mask & (1u << i))
        s += std::string(s.empty() ? "" : ", ") + kNames[i] + ": " + yaml_number(number(Range::positive(), kTypical[i], false));
    return "{" + s + "}";
  }

  std::string robot_defaults() {
    std::string s = "robot_defaults: {limits: " + limits();
    if (in_.chance(64)) s += ", radius: " + yaml_number(in_.uniform(0.02, 0.1));
    if (in_.chance(64)) s += ", head_offset: " + yaml_number(in_.uniform(0.005, 0.1));
    if (in_.chance(64)) s += ", wheel_separation: " + yaml_number(in_.uniform(0.04, 0.2));
    if (in_.chance(96)) s += ", safety_filter: " + strategy(registry_.filters.entries());
    return s + "}\n";
  }

  /// The team's robots: the leader at its origin, followers on set-points or
  /// behind it 0.3 m apart (no two footprints of at most 0.1 m overlap).
  std::string robot_list(const Team& t, const std::string& indent) {
    std::string s;
    for (std::size_t i = 0; i < t.size; ++i) {
      const std::string& name = robots_[static_cast<std::size_t>(t.robots[i])];
      s += indent + "- {name: " + name;
      const double theta = in_.chance(96) ? in_.uniform(-kPi, kPi) : 0.0;
      if (i > 0 && setpoints_.count(t.robots[i])) {
        s += ", pose: setpoints";
        if (in_.chance(64)) s += ", mirror: true";
      } else {
        const double side = i % 2 ? 1.0 : -1.0;
        const Vec2 p = t.origin + Vec2{-0.3 * static_cast<double>(i), i ? side * 0.15 : 0.0} +
                       (i ? Vec2{in_.uniform(-0.05, 0.05), in_.uniform(-0.05, 0.05)} : Vec2{});
        s += ", pose: [" + yaml_number(p.x) + ", " + yaml_number(p.y) + ", " + yaml_number(theta) + "]";
      }
      if (in_.chance(24)) s += ", limits: " + limits();
      if (in_.chance(24)) s += ", safety_filter: " + (in_.chance(96) ? std::string("null") : strategy(registry_.filters.entries()));
      s += "}\n";
    }
    return s;
  }

  std::string leader_map() {
    // One choice after the other (the operands of `+` are unsequenced).
    const std::string reference = strategy(registry_.references.entries());
    const std::string tracking = strategy(registry_.trackers.entries());
    return "{reference: " + reference + ", tracking: " + tracking + "}";
  }

  /// A registered law for follower `i` with drawn options, one that can
  /// have its leaders: the robots before it, and for a law that needs only
  /// poses also the later followers whose laws need only poses (drawn first:
  /// followers() draws from the last). Its number of leaders may depend on
  /// the options (a consensus law's offsets), so a law that does not fit
  /// gives way to the next registered one.
  void draw_law(Team& t, std::size_t i) {
    std::size_t later_poses_only = 0;
    for (const auto& [j, law] : t.laws) later_poses_only += j > i && law.poses_only ? 1 : 0;
    const auto& entries = registry_.formations.entries();
    const std::size_t first = in_.below(entries.size());
    for (std::size_t tries = 0; tries < entries.size(); ++tries) {
      auto it = entries.begin();
      std::advance(it, static_cast<std::ptrdiff_t>((first + tries) % entries.size()));
      Law law{&it->first, &it->second.params, draw_all(it->second.params)};
      const auto made = it->second.create(law.drawn.values);
      law.leaders = static_cast<std::size_t>(std::max(made->num_leaders(), 0));
      law.poses_only = !made->specs().needs_leader_commands;
      if (law.leaders == 0 || law.leaders > i + (law.poses_only ? later_poses_only : 0)) continue;
      t.laws[i] = std::move(law);
      return;
    }
    t.laws.erase(i);  // none fits: the follower is left out (the loader refuses that)
  }

  /// Follower `i`'s entry `{robot, leaders, law}` with as many leaders as its
  /// law takes: robots before it, and for a law that needs only poses also
  /// the later ones whose laws need only poses (the only cycles the loader
  /// accepts are among such laws); empty where too few robots qualify.
  std::string follower(const Team& t, std::size_t i) {
    if (!t.laws.count(i)) return {};
    const Law& law = t.laws.at(i);
    std::vector<std::size_t> candidates;
    for (std::size_t j = 0; j < t.size; ++j)
      if (j < i || (j > i && law.poses_only && t.laws.count(j) && t.laws.at(j).poses_only)) candidates.push_back(j);
    if (law.leaders == 0 || candidates.size() < law.leaders) return {};
    std::string leaders;
    for (std::size_t k = 0; k < law.leaders; ++k) {
      const std::size_t pick = in_.below(candidates.size());
      leaders += (k ? ", " : "") + robots_[static_cast<std::size_t>(t.robots[candidates[pick]])];
      candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(pick));
    }
    return "{robot: " + robots_[static_cast<std::size_t>(t.robots[i])] + ", leaders: [" + leaders + "], law: {type: " +
           *law.type + (law.drawn.yaml.empty() ? "" : ", " + law.drawn.yaml) + "}}";
  }

  /// Entries for the followers `which` of team `t`, each with a new law.
  std::string followers(Team& t, const std::vector<std::size_t>& which) {
    for (auto i = which.rbegin(); i != which.rend(); ++i) draw_law(t, *i);
    std::string s;
    for (std::size_t i : which) {
      const std::string f = follower(t, i);
      if (!f.empty()) s += (s.empty() ? "" : ", ") + f;  // one left out: the loader refuses the input
    }
    return s;
  }

  /// A preset (of the team's size) with drawn keys, as "preset: NAME, keys".
  std::string preset(const Team& t) {
    std::vector<const FormationPreset*> fit;
    for (const auto& [name, p] : registry_.formation_presets)
      if (static_cast<std::size_t>(p.num_robots) == t.size) fit.push_back(&p);
    if (fit.empty()) return {};
    const FormationPreset& p = *fit[in_.below(fit.size())];
    const Drawn d = draw_all(p.params);
    return "preset: " + p.name + (d.yaml.empty() ? "" : ", " + d.yaml);
  }

  /// The team's formation: a preset or a graph (empty for a lone leader).
  std::string formation(Team& t) {
    if (t.size < 2) return {};
    std::vector<std::size_t> all;
    for (std::size_t i = 1; i < t.size; ++i) {
      all.push_back(i);
      if (in_.chance(80)) setpoints_.insert(t.robots[i]);  // the loader decides whether they can be placed
    }
    if (in_.chance(64)) {
      if (const std::string p = preset(t); !p.empty()) return "{" + p + "}";
    }
    return "{followers: [" + followers(t, all) + "]}";
  }

  /// Up to two changes of the team's formation (formation_schedule.hpp): a
  /// trigger, transition bounds, new set-points and / or a new graph.
  std::string schedule(Team& t) {
    if (t.size < 2 || !in_.chance(64)) return {};
    static const char* kEvents[] = {"dropout", "cycle_enter", "cycle_leave", "narrow", "clear"};
    std::string s;
    for (std::size_t c = 0, n = 1 + in_.below(2); c < n; ++c) {
      std::string change;
      const std::size_t trigger = in_.below(6);
      if (trigger == 5) {
        change = "at: " + yaml_number(duration_ * in_.unit());
      } else {
        change = std::string("on: ") + kEvents[trigger];
        if (trigger == 0) change += ", robot: " + robots_[static_cast<std::size_t>(t.robots[in_.below(t.size)])];
        if (trigger >= 3) {
          if (in_.chance(96)) change += ", look_ahead: " + yaml_number(in_.uniform(0.1, 4.0));
          if (in_.chance(96)) change += ", margin: " + yaml_number(in_.uniform(0.0, 0.5));
          if (in_.chance(48)) change += ", width: " + yaml_number(in_.uniform(0.05, 2.0));
        }
      }
      for (const char* rate : {"l_rate_max", "l_accel_max", "psi_rate_max_deg", "psi_accel_max_deg"})
        if (in_.chance(64)) change += std::string(", ") + rate + ": " + yaml_number(in_.uniform(0.01, rate[0] == 'p' ? 90.0 : 1.0));
      const std::size_t what = in_.below(3);
      if (what == 0) {
        // New set-points: options of the follower's law with a set-point role.
        std::string points;
        for (const auto& [i, law] : t.laws) {
          if (!in_.chance(160)) continue;
          std::string options;
          for (const ParamInfo& p : *law.params) {
            if (!(p.roles & (kRoleDistanceSetpoint | kRoleBearingSetpoint | kRoleDisplacementSetpoint))) continue;
            options += (options.empty() ? "" : ", ") + p.name + ": " + draw(p).second;
          }
          if (!options.empty())
            points += (points.empty() ? "" : ", ") + robots_[static_cast<std::size_t>(t.robots[i])] + ": {" + options + "}";
        }
        change += ", setpoints: {" + points + "}";
      } else if (what == 1 || t.size != 3) {
        std::vector<std::size_t> some;
        for (std::size_t i = 1; i < t.size; ++i)
          if (in_.chance(128)) some.push_back(i);
        change += ", followers: [" + followers(t, some) + "]";
      } else if (const std::string p = preset(t); !p.empty()) {
        change += ", " + p;
      }
      s += std::string(c ? ", " : "") + "{" + change + "}";
    }
    return "[" + s + "]";
  }

  /// Each registered fault with probability 1/4, its options drawn.
  std::string faults() {
    std::string s;
    for (const auto& [name, entry] : registry_.faults.entries()) {
      if (!in_.chance(64)) continue;
      const Drawn d = draw_all(entry.params);
      s += "  " + name + ": {" + d.yaml + "}\n";
    }
    return s.empty() ? s : "faults:\n" + s;
  }

  ByteReader& in_;
  const StrategyRegistry& registry_;
  double dt_ = 0.01, duration_ = 1.0;
  std::vector<std::string> robots_;  // every robot's name, in file order
  std::vector<Team> teams_;
  std::set<int> setpoints_;          // robots placed on their set-points
};

}  // namespace lcform::fuzz
