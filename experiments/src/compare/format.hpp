// Number formatting shared by the compare outputs (private to src/compare).
#pragma once

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

namespace lcform::experiments::detail {

/// 10 significant digits: exact enough to compare runs, short enough to read;
/// "inf", "-inf" and "nan" as the OMPL parser and numpy read them.
inline std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// Empty when absent.
inline std::string num(const std::optional<double>& v) { return v ? num(*v) : std::string(); }

/// Fixed decimals for the report's tables.
inline std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return num(v);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace lcform::experiments::detail
