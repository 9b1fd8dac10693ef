// The two-variable quadratic program of the CBF safety filter
// (docs/equations.md section 14.3), solved exactly in a finite number of
// closed-form steps, templated on the scalar (double and ceres::Jet):
//
//   minimise |z - z0|^2  over z in R^2,
//   subject to  n_k . z >= beta_k  (half-planes, |n_k| = 1),  |z| <= R.
//
// Incremental active set (Seidel's 2-D method as RVO2's linearProgram1/2,
// van den Berg, Guy, Lin, Manocha 2011): take the constraints one at a time;
// while the current optimum satisfies constraint k it stays optimal; if it
// violates k, the new optimum lies on k's line, where the problem is one
// variable t along the line: the projection of z0 clamped to the interval
// that the earlier constraints and the disc leave, in closed form. No
// iteration to convergence, no tolerance: at most m (m + 1) / 2 line
// intersections for m constraints.
//
// Infeasible (some line's interval is empty): the `hard` constraints (the
// drive limits, listed first) are kept and the other (soft) constraints'
// largest violation max_k (beta_k - n_k . z) is minimised (RVO2's
// linearProgram3): each soft constraint that the current point violates by
// more than the current worst becomes the objective's direction, its
// bisectors with the earlier soft lines become constraints, and the same 2-D
// method finds the best point along it. The result is the command that
// violates the barriers least.
//
// A line is stored as RVO2 does: a point p on it and a unit direction u,
// feasible side to the left: det(u, z - p) >= 0, i.e. n = (-u.y, u.x),
// n . z >= n . p.
#pragma once

#include <cmath>
#include <span>

#include "lcform/core/fixed_buffer.hpp"
#include "lcform/core/scalar.hpp"

namespace lcform::controllers {

template <class T>
struct QpVec {
  T x{}, y{};
};

template <class T>
struct QpLine {
  QpVec<T> point;      // a point on the line
  QpVec<T> direction;  // unit; the feasible side is on its left
};

namespace qp_detail {

template <class T>
T det(const QpVec<T>& a, const QpVec<T>& b) {
  return a.x * b.y - a.y * b.x;
}
template <class T>
T dot(const QpVec<T>& a, const QpVec<T>& b) {
  return a.x * b.x + a.y * b.y;
}
template <class T>
QpVec<T> sub(const QpVec<T>& a, const QpVec<T>& b) {
  return {a.x - b.x, a.y - b.y};
}
template <class T>
QpVec<T> add_scaled(const QpVec<T>& a, const T& s, const QpVec<T>& b) {
  return {a.x + s * b.x, a.y + s * b.y};
}

// Lines closer to parallel than this (|det| of their unit directions) are
// treated as parallel; it only decides between two closed forms.
inline constexpr double kParallel = 1e-12;

/// The optimum on line `k` against lines [0, k) and the disc |z| <= radius
/// (RVO2 linearProgram1). `direction_opt`: maximise along `target` (a unit
/// vector) instead of approaching it. False if the line has no feasible point.
template <class T>
bool optimum_on_line(std::span<const QpLine<T>> lines, std::size_t k, const T& radius, const QpVec<T>& target,
                     bool direction_opt, QpVec<T>& result) {
  using std::sqrt;
  const QpLine<T>& line = lines[k];
  const T along = dot(line.point, line.direction);
  const T discriminant = along * along + radius * radius - dot(line.point, line.point);
  if (value_of(discriminant) < 0.0) return false;  // the disc lies wholly on the wrong side
  const T root = sqrt(discriminant);
  T t_left = -along - root;
  T t_right = -along + root;
  for (std::size_t i = 0; i < k; ++i) {
    const T denominator = det(line.direction, lines[i].direction);
    const T numerator = det(lines[i].direction, sub(line.point, lines[i].point));
    if (std::abs(value_of(denominator)) <= kParallel) {
      if (value_of(numerator) < 0.0) return false;  // parallel and on its wrong side
      continue;
    }
    const T t = numerator / denominator;
    if (value_of(denominator) >= 0.0) {
      if (value_of(t) < value_of(t_right)) t_right = t;
    } else {
      if (value_of(t) > value_of(t_left)) t_left = t;
    }
    if (value_of(t_left) > value_of(t_right)) return false;
  }
  T t;
  if (direction_opt) {
    t = value_of(dot(target, line.direction)) > 0.0 ? t_right : t_left;
  } else {
    t = dot(line.direction, sub(target, line.point));
    if (value_of(t) < value_of(t_left)) t = t_left;
    if (value_of(t) > value_of(t_right)) t = t_right;
  }
  result = add_scaled(line.point, t, line.direction);
  return true;
}

}  // namespace qp_detail

/// Solves the program over `lines` (RVO2 linearProgram2): the optimum in
/// `result`; returns lines.size() on success, else the index of the first
/// line that cannot be met together with those before it (`result` is then
/// the optimum over the lines before it).
template <class T>
std::size_t solve_half_plane_qp(std::span<const QpLine<T>> lines, const T& radius, const QpVec<T>& target,
                                bool direction_opt, QpVec<T>& result) {
  using qp_detail::det;
  using qp_detail::sub;
  using std::sqrt;
  if (direction_opt) {
    result = {target.x * radius, target.y * radius};
  } else {
    const T norm2 = target.x * target.x + target.y * target.y;
    if (value_of(norm2) > value_of(radius * radius)) {
      const T scale = radius / sqrt(norm2);
      result = {target.x * scale, target.y * scale};
    } else {
      result = target;
    }
  }
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (value_of(det(lines[k].direction, sub(lines[k].point, result))) > 0.0) {
      const QpVec<T> before = result;
      if (!qp_detail::optimum_on_line(lines, k, radius, target, direction_opt, result)) {
        result = before;
        return k;
      }
    }
  }
  return lines.size();
}

/// The scratch least_violating needs for a program of `lines` lines: for
/// soft line i it writes the `hard` lines and one bisector per soft line
/// before i, at most lines - 1 in all (and never fewer than one slot).
inline constexpr std::size_t least_violating_scratch_capacity(std::size_t lines) { return lines > 1 ? lines - 1 : 1; }

/// The least-violating point (RVO2 linearProgram3): lines [0, hard) are kept
/// exactly, the largest violation of lines [hard, m) is minimised, starting
/// from `result` as solve_half_plane_qp left it after failing at `first_failed`.
/// `scratch` holds at least least_violating_scratch_capacity(lines.size())
/// lines (every write is checked where assertions are on). Returns the
/// largest violation of a soft line at the result [in the units of z].
template <class T>
T least_violating(std::span<const QpLine<T>> lines, std::size_t hard, std::size_t first_failed, const T& radius,
                  std::span<QpLine<T>> scratch, QpVec<T>& result) {
  using qp_detail::det;
  using qp_detail::dot;
  using qp_detail::sub;
  using std::sqrt;
  T distance = T(0.0);
  for (std::size_t i = first_failed; i < lines.size(); ++i) {
    if (value_of(det(lines[i].direction, sub(lines[i].point, result))) <= value_of(distance)) continue;
    // Constraints of the 1-D search: the hard lines, and the bisectors of line i with each earlier soft line.
    std::size_t count = 0;
    for (std::size_t h = 0; h < hard; ++h) {
      LCFORM_ASSERT_FITS(count, scratch);
      scratch[count++] = lines[h];
    }
    for (std::size_t j = hard; j < i; ++j) {
      QpLine<T> line;
      const T determinant = det(lines[i].direction, lines[j].direction);
      if (std::abs(value_of(determinant)) <= qp_detail::kParallel) {
        if (value_of(dot(lines[i].direction, lines[j].direction)) > 0.0) continue;  // same direction: j is no tighter
        line.point = {T(0.5) * (lines[i].point.x + lines[j].point.x), T(0.5) * (lines[i].point.y + lines[j].point.y)};
      } else {
        const T s = det(lines[j].direction, sub(lines[i].point, lines[j].point)) / determinant;
        line.point = qp_detail::add_scaled(lines[i].point, s, lines[i].direction);
      }
      const QpVec<T> d = sub(lines[j].direction, lines[i].direction);
      const T length = sqrt(d.x * d.x + d.y * d.y);
      line.direction = {d.x / length, d.y / length};
      LCFORM_ASSERT_FITS(count, scratch);
      scratch[count++] = line;
    }
    const QpVec<T> before = result;
    const QpVec<T> outward{-lines[i].direction.y, lines[i].direction.x};
    const std::span<const QpLine<T>> projected(scratch.data(), count);
    // In principle this cannot fail; if rounding makes it, keep the point before.
    if (solve_half_plane_qp<T>(projected, radius, outward, true, result) < count) result = before;
    distance = det(lines[i].direction, sub(lines[i].point, result));
  }
  return distance;
}

}  // namespace lcform::controllers
