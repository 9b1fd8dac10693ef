// The options of strategies as Python sees them: declared in Python
// (lcform.Option's declarations) and read as ParamInfo, values handed to a
// Python strategy's constructor as a dict, and every registered strategy
// with its options for lcform.strategies().
#include "strategy_options.hpp"

#include <pybind11/stl.h>

#include <cmath>

#include "lcform/core/types.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform::python {

namespace {

ParamKind kind_of(const std::string& kind) {
  if (kind == "real") return ParamKind::real;
  if (kind == "integer") return ParamKind::integer;
  if (kind == "boolean") return ParamKind::boolean;
  if (kind == "text") return ParamKind::text;
  if (kind == "real_list") return ParamKind::real_list;
  if (kind == "point") return ParamKind::point;
  if (kind == "point_list") return ParamKind::point_list;
  throw py::value_error("option kind '" + kind +
                        "': expected real, integer, boolean, text, real_list, point or point_list");
}

ParamValue value_from_python(ParamKind kind, const py::handle& v) {
  switch (kind) {
    case ParamKind::real:
    case ParamKind::integer: return v.cast<double>();
    case ParamKind::boolean: return v.cast<bool>();
    case ParamKind::text: return v.cast<std::string>();
    case ParamKind::real_list: return v.cast<std::vector<double>>();
    case ParamKind::point: {
      const auto p = v.cast<std::vector<double>>();
      if (p.size() != 2) throw py::value_error("a point option's default must be [x, y]");
      return Vec2{p[0], p[1]};
    }
    case ParamKind::point_list: {
      std::vector<Vec2> points;
      for (const auto& p : v.cast<std::vector<std::vector<double>>>()) {
        if (p.size() != 2) throw py::value_error("a point_list option's default must be [[x, y], ...]");
        points.push_back(Vec2{p[0], p[1]});
      }
      if (points.empty()) throw py::value_error("a point_list option's default needs at least one [x, y]");
      return points;
    }
    default: throw py::value_error("unsupported option kind");
  }
}

}  // namespace

py::object value_to_python(const ParamInfo& info, const ParamValue& value) {
  if (info.kind == ParamKind::integer) return py::int_(static_cast<long long>(std::get<double>(value)));
  return std::visit(
      [](const auto& v) -> py::object {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, Vec2>) return py::make_tuple(v.x, v.y);
        else if constexpr (std::is_same_v<V, std::vector<Vec2>>) {
          py::list l;
          for (const Vec2& p : v) l.append(py::make_tuple(p.x, p.y));
          return l;
        } else if constexpr (std::is_same_v<V, ParamRecords>) return py::none();
        else return py::cast(v);
      },
      value);
}

std::vector<ParamInfo> param_infos(const py::list& options) {
  std::vector<ParamInfo> out;
  for (const py::handle& item : options) {
    const py::dict o = item.cast<py::dict>();
    ParamInfo p;
    p.name = o["name"].cast<std::string>();
    p.kind = kind_of(o["kind"].cast<std::string>());
    p.unit = o["unit"].cast<std::string>();
    p.description = o["description"].cast<std::string>();
    if (!o["min"].is_none()) p.range.min = o["min"].cast<double>();
    if (!o["max"].is_none()) p.range.max = o["max"].cast<double>();
    p.range.min_open = o["min_open"].cast<bool>();
    p.range.max_open = o["max_open"].cast<bool>();
    p.tunable = o["tunable"].cast<bool>() && p.kind == ParamKind::real;
    p.choices = o["choices"].cast<std::vector<std::string>>();
    p.list_size = o["list_size"].cast<std::size_t>();
    p.default_value = value_from_python(p.kind, o["default"]);
    // What the option means to core (formation schedules, the dropout
    // fallback, the k dt check), as a built-in law declares it.
    for (const std::string& role : o["roles"].cast<std::vector<std::string>>()) {
      if (role == "decay_rate") p.roles |= kRoleDecayRate;
      else if (role == "distance_setpoint") p.roles |= kRoleDistanceSetpoint;
      else if (role == "bearing_setpoint") p.roles |= kRoleBearingSetpoint;
      else if (role == "displacement_setpoint") p.roles |= kRoleDisplacementSetpoint;
      else if (role == "distance_gain") p.roles |= kRoleDistanceGain;
      else if (role == "bearing_gain") p.roles |= kRoleBearingGain;
      else
        throw py::value_error("option '" + p.name + "': role '" + role +
                              "': expected decay_rate, distance_setpoint, bearing_setpoint, displacement_setpoint, distance_gain or bearing_gain");
    }
    if (p.unit == "deg") p.si_per_unit = kPi / 180.0;  // how core sets a value it measured (a bearing set-point)
    out.push_back(std::move(p));
  }
  return out;
}

py::dict options_dict(const std::vector<ParamInfo>& infos, const ParamValues& values) {
  py::dict d;
  for (const ParamInfo& info : infos) {
    const auto it = values.find(info.name);
    d[py::str(info.name)] = value_to_python(info, it != values.end() ? it->second : info.default_value);
  }
  return d;
}

namespace {

py::dict range_dict(const ParamInfo& p) {
  py::dict r;
  r["min"] = std::isinf(p.range.min) ? py::object(py::none()) : py::object(py::float_(p.range.min));
  r["max"] = std::isinf(p.range.max) ? py::object(py::none()) : py::object(py::float_(p.range.max));
  r["min_open"] = p.range.min_open;
  r["max_open"] = p.range.max_open;
  r["text"] = p.range.describe();
  return r;
}

py::list options_list(const std::vector<ParamInfo>& params) {
  py::list out;
  for (const ParamInfo& p : params) {
    py::dict o;
    o["name"] = p.name;
    o["kind"] = to_string(p.kind);
    o["unit"] = p.unit;
    o["default"] = value_to_python(p, p.default_value);
    o["default_text"] = format_value(p.default_value);
    o["range"] = range_dict(p);
    o["choices"] = p.choices;
    o["tunable"] = p.tunable;
    o["description"] = p.description;
    out.append(o);
  }
  return out;
}

template <class Registry>
py::dict registry_dict(const Registry& registry) {
  py::dict out;
  for (const auto& [name, entry] : registry.entries()) {
    py::dict e;
    e["description"] = entry.description;
    e["origin"] = entry.origin;
    e["exact_derivatives"] = entry.templated();
    e["options"] = options_list(entry.params);
    out[py::str(name)] = e;
  }
  return out;
}

}  // namespace

py::dict strategies_dict() {
  const StrategyRegistry& r = experiments::strategies();
  py::dict out;
  out["reference"] = registry_dict(r.references);
  out["tracking"] = registry_dict(r.trackers);
  out["formation"] = registry_dict(r.formations);
  out["faults"] = registry_dict(r.faults);
  py::dict presets;
  for (const auto& [name, preset] : r.formation_presets) {
    py::dict e;
    e["description"] = preset.description;
    e["origin"] = preset.origin;
    e["robots"] = preset.num_robots;
    e["options"] = options_list(preset.params);
    presets[py::str(name)] = e;
  }
  out["formation_presets"] = presets;
  return out;
}

}  // namespace lcform::python
