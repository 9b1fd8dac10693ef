#include "lcform/core/params.hpp"

#include <sstream>

namespace lcform {

namespace {
std::string number(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}
}  // namespace

std::string Range::describe() const {
  // Built with a stream: g++ 12 -O3 warns falsely (-Wrestrict) on chained string +.
  const bool lo = std::isfinite(min);
  const bool hi = std::isfinite(max);
  std::ostringstream s;
  s.precision(12);
  if (!lo && !hi) {
    s << "any finite number";
  } else if (lo && !hi) {
    s << (min_open ? "> " : ">= ") << min;
  } else if (!lo && hi) {
    s << (max_open ? "< " : "<= ") << max;
  } else {
    s << (min_open ? "(" : "[") << min << ", " << max << (max_open ? ")" : "]");
  }
  return s.str();
}

std::string to_string(ParamKind kind) {
  switch (kind) {
    case ParamKind::real: return "real";
    case ParamKind::integer: return "integer";
    case ParamKind::boolean: return "bool";
    case ParamKind::point: return "point [x, y]";
    case ParamKind::point_list: return "list of points [[x, y], ...]";
    case ParamKind::text: return "text";
    case ParamKind::real_list: return "list of numbers";
    case ParamKind::records: return "list of records";
  }
  return "?";
}

std::string format_value(const ParamValue& value) {
  struct Visitor {
    std::string operator()(double v) const { return number(v); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const Vec2& p) const {
      std::ostringstream s;
      s << "[" << number(p.x) << ", " << number(p.y) << "]";
      return s.str();
    }
    std::string operator()(const std::vector<Vec2>& ps) const {
      std::ostringstream s;
      s << "[";
      for (std::size_t i = 0; i < ps.size(); ++i) s << (i ? ", " : "") << (*this)(ps[i]);
      s << "]";
      return s.str();
    }
    std::string operator()(const std::string& t) const { return t; }
    std::string operator()(const std::vector<double>& xs) const {
      std::ostringstream s;
      s << "[";
      for (std::size_t i = 0; i < xs.size(); ++i) s << (i ? ", " : "") << number(xs[i]);
      s << "]";
      return s.str();
    }
    std::string operator()(const ParamRecords& r) const {
      // {a: 1, b: x} per record, fields in name order: deterministic text for comparisons and `lcform list`.
      std::ostringstream s;
      s << "[";
      const std::vector<ParamValues>& items = record_items(r);
      for (std::size_t i = 0; i < items.size(); ++i) {
        s << (i ? ", " : "") << "{";
        bool first = true;
        for (const auto& [name, v] : items[i]) {
          s << (first ? "" : ", ") << name << ": " << std::visit(*this, v);
          first = false;
        }
        s << "}";
      }
      s << "]";
      return s.str();
    }
  };
  return std::visit(Visitor{}, value);
}

ParamRecords make_records(std::vector<ParamValues> items) {
  auto list = std::make_shared<RecordItems>();
  list->list = std::move(items);
  return ParamRecords{std::move(list)};
}

const std::vector<ParamValues>& record_items(const ParamRecords& records) {
  static const std::vector<ParamValues> none;
  return records.items ? records.items->list : none;
}

ParamValues default_values(const std::vector<ParamInfo>& params) {
  ParamValues values;
  for (const ParamInfo& p : params) values[p.name] = p.default_value;
  return values;
}

}  // namespace lcform
