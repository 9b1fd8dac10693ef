// The two scalars the control loop runs on: double for values, and
// ceres::Jet (dual numbers carrying kJetSize partial derivatives) for the
// tuner, which differentiates a whole simulated run with respect to the gains
// by running the same step on Jets (docs/equations.md section 10).
//
// ceres/jet.h is header-only (it needs Eigen, not the Ceres library), so
// core uses it without linking Ceres. kJetSize is part of the plugin ABI tag:
// a strategy compiled for another Jet size cannot be loaded.
#pragma once

#include <ceres/jet.h>

#include <type_traits>

namespace lcform {

/// Partial derivatives one Jet carries. A tuning evaluation with p exact
/// derivatives runs ceil(p / kJetSize) Jet simulations (benchmarks/README.md
/// states the cost per pass).
inline constexpr int kJetSize = 8;
using Jet = ceres::Jet<double, kJetSize>;

/// The value of a scalar (a Jet's real part).
inline double value_of(double x) { return x; }
template <class S, int N>
double value_of(const ceres::Jet<S, N>& x) {
  return x.a;
}

template <class T>
inline constexpr bool is_jet_v = !std::is_same_v<T, double>;

}  // namespace lcform
