// Declared parameters of a strategy, as OMPL's declareParam does: each option
// is declared once with its name, unit, range and description, and the
// scenario loader, `lcform list`, `--set` and the tuner all read that one
// declaration. A ParamTable binds the declarations to the members of a
// strategy's Options struct, whose member initialisers are the defaults.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "lcform/core/types.hpp"

namespace lcform {

enum class ParamKind { real, integer, boolean, point, point_list };

using ParamValue = std::variant<double, bool, Vec2, std::vector<Vec2>>;
using ParamValues = std::map<std::string, ParamValue>;

/// An allowed range of a real or integer parameter, in the file's units.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;  // true: value must be > min
  bool max_open = false;  // true: value must be < max

  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range any() { return {}; }

  bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (min_open ? !(v > min) : !(v >= min)) return false;
    if (max_open ? !(v < max) : !(v <= max)) return false;
    return true;
  }
  std::string describe() const;
};

struct ParamInfo {
  std::string name;
  ParamKind kind = ParamKind::real;
  std::string unit;         // as written in the file ("m", "rad/s", "deg", "1/s", "")
  std::string description;
  Range range;              // for real and integer
  ParamValue default_value;
  bool tunable = false;     // a real number the tuner may vary
};

std::string to_string(ParamKind kind);
std::string format_value(const ParamValue& value);

/// Binds declared parameters to the members of an Options struct.
template <class Options>
class ParamTable {
 public:
  ParamTable& real(std::string name, double Options::*member, std::string unit,
                   std::string description, Range range) {
    add(std::move(name), ParamKind::real, std::move(unit), std::move(description), range, true,
        [member](Options& o, const ParamValue& v) { o.*member = std::get<double>(v); },
        [member](const Options& o) { return ParamValue{o.*member}; });
    return *this;
  }
  /// An angle stored in radians in Options, written in degrees in the file.
  ParamTable& degrees(std::string name, double Options::*member_rad, std::string description,
                      Range range_deg) {
    add(std::move(name), ParamKind::real, "deg", std::move(description), range_deg, true,
        [member_rad](Options& o, const ParamValue& v) { o.*member_rad = deg_to_rad(std::get<double>(v)); },
        [member_rad](const Options& o) { return ParamValue{rad_to_deg(o.*member_rad)}; });
    return *this;
  }
  ParamTable& integer(std::string name, int Options::*member, std::string description, Range range) {
    add(std::move(name), ParamKind::integer, "", std::move(description), range, false,
        [member](Options& o, const ParamValue& v) { o.*member = static_cast<int>(std::get<double>(v)); },
        [member](const Options& o) { return ParamValue{static_cast<double>(o.*member)}; });
    return *this;
  }
  ParamTable& flag(std::string name, bool Options::*member, std::string description) {
    add(std::move(name), ParamKind::boolean, "", std::move(description), Range{}, false,
        [member](Options& o, const ParamValue& v) { o.*member = std::get<bool>(v); },
        [member](const Options& o) { return ParamValue{o.*member}; });
    return *this;
  }
  ParamTable& point(std::string name, Vec2 Options::*member, std::string unit, std::string description) {
    add(std::move(name), ParamKind::point, std::move(unit), std::move(description), Range{}, false,
        [member](Options& o, const ParamValue& v) { o.*member = std::get<Vec2>(v); },
        [member](const Options& o) { return ParamValue{o.*member}; });
    return *this;
  }
  ParamTable& points(std::string name, std::vector<Vec2> Options::*member, std::string unit,
                     std::string description) {
    add(std::move(name), ParamKind::point_list, std::move(unit), std::move(description), Range{}, false,
        [member](Options& o, const ParamValue& v) { o.*member = std::get<std::vector<Vec2>>(v); },
        [member](const Options& o) { return ParamValue{o.*member}; });
    return *this;
  }

  /// Declarations with the defaults of a default-constructed Options.
  std::vector<ParamInfo> infos() const {
    const Options defaults{};
    std::vector<ParamInfo> out;
    for (const Entry& e : entries_) {
      ParamInfo info = e.info;
      info.default_value = e.get(defaults);
      out.push_back(std::move(info));
    }
    return out;
  }

  /// Options from (validated) values; names not given keep their defaults.
  Options build(const ParamValues& values) const {
    Options o{};
    for (const Entry& e : entries_) {
      const auto it = values.find(e.info.name);
      if (it != values.end()) e.set(o, it->second);
    }
    return o;
  }

 private:
  struct Entry {
    ParamInfo info;
    std::function<void(Options&, const ParamValue&)> set;
    std::function<ParamValue(const Options&)> get;
  };
  void add(std::string name, ParamKind kind, std::string unit, std::string description, Range range,
           bool tunable, std::function<void(Options&, const ParamValue&)> set,
           std::function<ParamValue(const Options&)> get) {
    ParamInfo info;
    info.name = std::move(name);
    info.kind = kind;
    info.unit = std::move(unit);
    info.description = std::move(description);
    info.range = range;
    info.tunable = tunable;
    entries_.push_back(Entry{std::move(info), std::move(set), std::move(get)});
  }
  std::vector<Entry> entries_;
};

}  // namespace lcform
