// Number formatting shared by the compare outputs (private to src/compare).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

namespace lcform::experiments::detail {

/// The shortest text that reads back as exactly the same double
/// (std::to_chars), so that the outputs can be rebuilt bit for bit from
/// results.csv (merged shards); "inf", "-inf" and "nan" as the OMPL parser
/// and numpy read them.
inline std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::string(buf, end);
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
