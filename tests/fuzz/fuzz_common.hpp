// Shared by the libFuzzer targets: the registry with every strategy, and the
// report of a bug (an input that breaks a target's contract).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "lcform/experiments/strategies.hpp"

namespace lcform::fuzz {

inline const StrategyRegistry& registry() { return experiments::strategies(); }

[[noreturn]] inline void bug(const char* target, const char* what, const std::string& detail) {
  std::fprintf(stderr, "%s: %s: %s\n", target, what, detail.c_str());
  std::abort();
}

}  // namespace lcform::fuzz
