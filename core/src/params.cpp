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
  };
  return std::visit(Visitor{}, value);
}

}  // namespace lcform
