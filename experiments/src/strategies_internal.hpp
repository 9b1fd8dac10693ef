// The registry behind strategies(), writable: only plugin loading
// (plugins.cpp) adds to it, before any file is read or thread started.
#pragma once

#include "lcform/core/registry.hpp"

namespace lcform::experiments::detail {

StrategyRegistry& mutable_strategies();

}  // namespace lcform::experiments::detail
