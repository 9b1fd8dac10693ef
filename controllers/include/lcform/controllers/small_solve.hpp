// 2x2 linear solves and a command bound used by the formation laws
// (docs/equations.md section 4, "Singularities": detect, then degrade safely).
//
// The laws solve a normalised system A x = c with unit-free rows, so that one
// threshold on det A and one damping lambda mean the same at every l and d.
// Pure templated functions (T = double or ceres::Jet), branches only on values.
#pragma once

#include <cmath>

#include "lcform/core/types.hpp"

namespace lcform::controllers {

/// A 2x2 system A x = c, row-major.
template <class T>
struct System2_ {
  T a[2][2]{};
  T c[2]{};
};

template <class T>
struct Vec2_ {
  T x0{};
  T x1{};
};

template <class T>
T determinant(const System2_<T>& s) {
  return s.a[0][0] * s.a[1][1] - s.a[0][1] * s.a[1][0];
}

/// Cramer's rule. The caller guarantees det != 0 (it checks the normalised
/// determinant against det_min first).
template <class T>
Vec2_<T> solve_cramer(const System2_<T>& s) {
  const T det = determinant(s);
  return {(s.c[0] * s.a[1][1] - s.a[0][1] * s.c[1]) / det,
          (s.a[0][0] * s.c[1] - s.c[0] * s.a[1][0]) / det};
}

/// Damped least squares x = A^T (A A^T + lambda^2 I)^-1 c. For lambda > 0 the
/// matrix inverted is symmetric positive definite, with determinant at least
/// lambda^4, so the result is finite for every A, singular or not; it is the
/// x that minimises |A x - c|^2 + lambda^2 |x|^2.
template <class T>
Vec2_<T> solve_damped_least_squares(const System2_<T>& s, double lambda) {
  const double lambda2 = lambda * lambda;
  const T m00 = s.a[0][0] * s.a[0][0] + s.a[0][1] * s.a[0][1] + lambda2;
  const T m01 = s.a[0][0] * s.a[1][0] + s.a[0][1] * s.a[1][1];
  const T m11 = s.a[1][0] * s.a[1][0] + s.a[1][1] * s.a[1][1] + lambda2;
  const T det = m00 * m11 - m01 * m01;
  const T y0 = (m11 * s.c[0] - m01 * s.c[1]) / det;
  const T y1 = (m00 * s.c[1] - m01 * s.c[0]) / det;
  return {s.a[0][0] * y0 + s.a[1][0] * y1, s.a[0][1] * y0 + s.a[1][1] * y1};
}

/// Scales v [m/s] and omega [rad/s] by one common factor so that |v| <= v_bound
/// and |omega| <= omega_bound; one factor keeps the curvature omega / v, as the
/// drive's own magnitude limit does (core/drive.hpp).
template <class T>
Twist_<T> bound_twist(const Twist_<T>& u, double v_bound, double omega_bound) {
  using std::abs;
  T scale = T(1.0);
  const T av = abs(u.v);
  const T aw = abs(u.omega);
  if (av > v_bound) scale = T(v_bound) / av;
  if (aw > omega_bound) {
    const T s_omega = T(omega_bound) / aw;
    if (s_omega < scale) scale = s_omega;
  }
  return {scale * u.v, scale * u.omega};
}

}  // namespace lcform::controllers
