// Declared parameters of a strategy, as OMPL's declareParam does: each option
// is declared once with its name, unit, range and description, and the
// scenario loader and writer, `lcform list`, `--set` and the tuner all read
// that one declaration. A ParamTable binds the declarations to the members of
// a strategy's Options struct, whose member initialisers are the defaults.
//
// Options of a strategy written on the scalar template (templated on T =
// double or Jet) hold their tunable reals as T: the table's `tunable` entries
// bind those members, and `build(values, seeds)` makes the Jet instance whose
// tuned options carry derivatives. Roles (ParamRole) tell core what an option
// means without core knowing its name: the k dt <= 1 check of decay rates,
// the set-points and gains of the dropout fallback.
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "lcform/core/scalar.hpp"
#include "lcform/core/types.hpp"

namespace lcform {

enum class ParamKind {
  real,         // a number in the unit given
  integer,      // a whole number
  boolean,      // true / false
  point,        // [x, y]
  point_list,   // [[x, y], ...]
  text,         // a string; with `choices`, one of them
  real_list,    // [a, b, ...]; `list_size` > 0 fixes the length
  records,      // a list of maps, each with the declared `fields`
};

struct RecordItems;
/// A list of records (each a complete ParamValues), shared and immutable once read.
struct ParamRecords {
  std::shared_ptr<const RecordItems> items;
};

using ParamValue = std::variant<double, bool, Vec2, std::vector<Vec2>, std::string, std::vector<double>, ParamRecords>;
using ParamValues = std::map<std::string, ParamValue>;

struct RecordItems {
  std::vector<ParamValues> list;
};

/// Makes a ParamRecords value from its items.
ParamRecords make_records(std::vector<ParamValues> items);
/// The items of a records value (empty when none).
const std::vector<ParamValues>& record_items(const ParamRecords& records);

/// What an option means to core, independent of its name (bit flags).
enum ParamRole : unsigned {
  kRoleNone = 0u,
  kRoleDecayRate = 1u << 0,         // an error decays as e' = -k e: the sampled loop needs k dt <= 1
  kRoleDistanceSetpoint = 1u << 1,  // l_d [m] of the law's distance constraint(s)
  kRoleBearingSetpoint = 1u << 2,   // psi_d of the law's bearing constraint(s)
  kRoleDistanceGain = 1u << 3,      // decay rate of a distance error [1/s]
  kRoleBearingGain = 1u << 4,       // decay rate of a bearing error [1/s]
  // A point list [[dx, dy], ...] [m] whose points are the set-points of the
  // law's displacement constraints, two per point (x then y: kinds dx, dy).
  kRoleDisplacementSetpoint = 1u << 5,
  // The smallest normalised determinant [-] of the law's geometry below which
  // its step is singular (for two distance constraints: the sine of the angle
  // at the follower's head between its leaders, docs/equations.md section 4).
  // A formation change must leave the geometry above it (section 17).
  kRoleSingularMargin = 1u << 6,
};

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

/// A second way of writing a real_list: a map whose keys fill list elements,
/// each value times `factor` (e.g. {position: m, heading_deg: deg} for [x, y, theta]).
struct MapFormKey {
  std::string key;
  std::vector<std::size_t> elements;  // the list elements the key's value fills
  double factor = 1.0;                // file value times this is the element's value
};

struct ParamInfo {
  std::string name;
  ParamKind kind = ParamKind::real;
  std::string unit;         // as written in the file ("m", "rad/s", "deg", "1/s", "")
  std::string description;
  Range range;              // real, integer, and each element of a real_list
  ParamValue default_value;
  bool tunable = false;     // a real number the tuner may vary (`tunable` in the table)
  unsigned roles = kRoleNone;
  double si_per_unit = 1.0; // the file unit in SI units (deg: pi / 180): how core sets a value it measured
  std::vector<std::string> choices;   // text: the allowed values (empty: any non-empty text)
  bool robot_name = false;            // text: the name of one of the scenario's robots
  std::size_t list_size = 0;          // real_list: the exact length (0: any length >= 1)
  std::vector<MapFormKey> map_form;   // real_list: the map form's keys (empty: list form only)
  std::vector<ParamInfo> fields;      // records: the declared fields of every record
  bool required = false;              // a record's field that must be given (no default)
};

std::string to_string(ParamKind kind);
std::string format_value(const ParamValue& value);

/// The declared defaults of a parameter list as complete parameter values.
ParamValues default_values(const std::vector<ParamInfo>& params);

/// One tuned option of one strategy instance: its name and its value as a Jet.
struct JetSeed {
  std::string name;
  Jet value;
};
using JetSeeds = std::vector<JetSeed>;

/// Binds declared parameters to the members of an Options struct.
template <class Options>
class ParamTable {
 public:
  /// A real option that is not tuned (a threshold, a bound, a count).
  ParamTable& real(std::string name, double Options::*member, std::string unit, std::string description,
                   Range range, unsigned roles = kRoleNone) {
    Entry& e = add(std::move(name), ParamKind::real, std::move(unit), std::move(description), range);
    e.info.roles = roles;
    e.set = [member](Options& o, const ParamValue& v) { o.*member = std::get<double>(v); };
    e.get = [member](const Options& o) { return ParamValue{o.*member}; };
    return *this;
  }
  /// A real option the tuner may vary. M is double, or the strategy's scalar T
  /// (then the Jet instance's member carries the tuner's derivative).
  template <class M>
  ParamTable& tunable(std::string name, M Options::*member, std::string unit, std::string description,
                      Range range, unsigned roles = kRoleNone) {
    Entry& e = add(std::move(name), ParamKind::real, std::move(unit), std::move(description), range);
    e.info.tunable = true;
    e.info.roles = roles;
    e.set = [member](Options& o, const ParamValue& v) { o.*member = M(std::get<double>(v)); };
    e.get = [member](const Options& o) { return ParamValue{value_of(o.*member)}; };
    e.seed = [member](Options& o, const Jet& j) { assign_seed(o.*member, j); };
    return *this;
  }
  /// An angle stored in radians in Options, written in degrees in the file (not tuned).
  ParamTable& degrees(std::string name, double Options::*member_rad, std::string description, Range range_deg,
                      unsigned roles = kRoleNone) {
    Entry& e = add(std::move(name), ParamKind::real, "deg", std::move(description), range_deg);
    e.info.roles = roles;
    e.info.si_per_unit = kPi / 180.0;
    e.set = [member_rad](Options& o, const ParamValue& v) { o.*member_rad = deg_to_rad(std::get<double>(v)); };
    e.get = [member_rad](const Options& o) { return ParamValue{rad_to_deg(o.*member_rad)}; };
    return *this;
  }
  /// A tunable angle: radians in Options (double or T), degrees in the file;
  /// the tuner's derivative is per degree, as the file's key.
  template <class M>
  ParamTable& tunable_degrees(std::string name, M Options::*member_rad, std::string description, Range range_deg,
                              unsigned roles = kRoleNone) {
    Entry& e = add(std::move(name), ParamKind::real, "deg", std::move(description), range_deg);
    e.info.tunable = true;
    e.info.roles = roles;
    e.info.si_per_unit = kPi / 180.0;
    e.set = [member_rad](Options& o, const ParamValue& v) { o.*member_rad = M(deg_to_rad(std::get<double>(v))); };
    e.get = [member_rad](const Options& o) { return ParamValue{rad_to_deg(value_of(o.*member_rad))}; };
    e.seed = [member_rad](Options& o, const Jet& j) { assign_seed(o.*member_rad, j * (kPi / 180.0)); };
    return *this;
  }
  ParamTable& integer(std::string name, int Options::*member, std::string description, Range range) {
    Entry& e = add(std::move(name), ParamKind::integer, "", std::move(description), range);
    e.set = [member](Options& o, const ParamValue& v) { o.*member = static_cast<int>(std::get<double>(v)); };
    e.get = [member](const Options& o) { return ParamValue{static_cast<double>(o.*member)}; };
    return *this;
  }
  ParamTable& flag(std::string name, bool Options::*member, std::string description) {
    Entry& e = add(std::move(name), ParamKind::boolean, "", std::move(description), Range{});
    e.set = [member](Options& o, const ParamValue& v) { o.*member = std::get<bool>(v); };
    e.get = [member](const Options& o) { return ParamValue{o.*member}; };
    return *this;
  }
  ParamTable& point(std::string name, Vec2 Options::*member, std::string unit, std::string description) {
    Entry& e = add(std::move(name), ParamKind::point, std::move(unit), std::move(description), Range{});
    e.set = [member](Options& o, const ParamValue& v) { o.*member = std::get<Vec2>(v); };
    e.get = [member](const Options& o) { return ParamValue{o.*member}; };
    return *this;
  }
  ParamTable& points(std::string name, std::vector<Vec2> Options::*member, std::string unit,
                     std::string description, unsigned roles = kRoleNone) {
    Entry& e = add(std::move(name), ParamKind::point_list, std::move(unit), std::move(description), Range{});
    e.info.roles = roles;
    e.set = [member](Options& o, const ParamValue& v) { o.*member = std::get<std::vector<Vec2>>(v); };
    e.get = [member](const Options& o) { return ParamValue{o.*member}; };
    return *this;
  }
  /// A string option: one of `choices` (empty: any non-empty text).
  ParamTable& choice(std::string name, std::string Options::*member, std::vector<std::string> choices,
                     std::string description) {
    Entry& e = add(std::move(name), ParamKind::text, "", std::move(description), Range{});
    e.info.choices = std::move(choices);
    e.set = [member](Options& o, const ParamValue& v) { o.*member = std::get<std::string>(v); };
    e.get = [member](const Options& o) { return ParamValue{o.*member}; };
    return *this;
  }
  /// The name of one of the scenario's robots (checked by the loader).
  ParamTable& robot(std::string name, std::string Options::*member, std::string description) {
    Entry& e = add(std::move(name), ParamKind::text, "", std::move(description), Range{});
    e.info.robot_name = true;
    e.set = [member](Options& o, const ParamValue& v) { o.*member = std::get<std::string>(v); };
    e.get = [member](const Options& o) { return ParamValue{o.*member}; };
    return *this;
  }
  /// A list of reals, each in `element_range`; `size` > 0 fixes its length.
  /// `map_form`: the keys of an equivalent map form (see MapFormKey).
  ParamTable& reals(std::string name, std::vector<double> Options::*member, std::size_t size, std::string unit,
                    std::string description, Range element_range, std::vector<MapFormKey> map_form = {}) {
    Entry& e = add(std::move(name), ParamKind::real_list, std::move(unit), std::move(description), element_range);
    e.info.list_size = size;
    e.info.map_form = std::move(map_form);
    e.set = [member](Options& o, const ParamValue& v) { o.*member = std::get<std::vector<double>>(v); };
    e.get = [member](const Options& o) { return ParamValue{o.*member}; };
    return *this;
  }
  /// A list of records, each an `Record` struct declared by `fields`.
  template <class Record>
  ParamTable& records(std::string name, std::vector<Record> Options::*member, const ParamTable<Record>& fields,
                      std::string description) {
    Entry& e = add(std::move(name), ParamKind::records, "", std::move(description), Range{});
    e.info.fields = fields.infos();
    const ParamTable<Record>* table = &fields;  // tables are static: they outlive every Options
    e.set = [member, table](Options& o, const ParamValue& v) {
      (o.*member).clear();
      for (const ParamValues& item : record_items(std::get<ParamRecords>(v))) (o.*member).push_back(table->build(item));
    };
    e.get = [member, table](const Options& o) {
      std::vector<ParamValues> items;
      for (const Record& r : o.*member) items.push_back(table->values(r));
      return ParamValue{make_records(std::move(items))};
    };
    return *this;
  }

  /// Marks the last declared option as required (a record's field with no default).
  ParamTable& required() {
    entries_.back().info.required = true;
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

  /// Options from values, then the tuned options `seeds` as Jets (only on
  /// tunable entries; a seed naming any other option is ignored).
  Options build(const ParamValues& values, const JetSeeds& seeds) const {
    Options o = build(values);
    for (const JetSeed& s : seeds)
      for (const Entry& e : entries_)
        if (e.info.name == s.name && e.seed) e.seed(o, s.value);
    return o;
  }

  /// The values of an Options struct (every declared parameter).
  ParamValues values(const Options& o) const {
    ParamValues out;
    for (const Entry& e : entries_) out[e.info.name] = e.get(o);
    return out;
  }

 private:
  struct Entry {
    ParamInfo info;
    std::function<void(Options&, const ParamValue&)> set;
    std::function<ParamValue(const Options&)> get;
    std::function<void(Options&, const Jet&)> seed;  // tunable entries only
  };
  template <class M>
  static void assign_seed(M& member, const Jet& j) {
    if constexpr (std::is_same_v<M, double>) {
      member = j.a;  // a double member cannot carry a derivative (the registry sends such strategies to central differences)
    } else {
      member = j;
    }
  }
  Entry& add(std::string name, ParamKind kind, std::string unit, std::string description, Range range) {
    Entry e;
    e.info.name = std::move(name);
    e.info.kind = kind;
    e.info.unit = std::move(unit);
    e.info.description = std::move(description);
    e.info.range = range;
    entries_.push_back(std::move(e));
    return entries_.back();
  }
  std::vector<Entry> entries_;
};

}  // namespace lcform
