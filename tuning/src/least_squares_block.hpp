// Private to lcform_tuning: one scenario's least-squares block reduced to
// what a Gauss-Newton / Levenberg-Marquardt solver uses of it, before Ceres
// sees it. A training scenario has m = (steps x residuals per step), tens of
// thousands of rows, in n parameters (a handful): Ceres' own work on the full
// block (copying, checking and scaling the m x n Jacobian, its QR
// factorisation) is O(m n) per evaluation and runs on one thread, a fifth
// of a tuning run's time. The reduced block, computed on the evaluation's
// threads, has n + 1 rows: with J = Q R (Householder QR, Q m x m orthogonal,
// R n x n upper triangular) and q = Q^T r,
//
//   r' = [q_1 .. q_n, |q_(n+1) .. q_m|],   J' = [R; 0],
//
// so |r'|^2 = |r|^2 (the cost), J'^T r' = R^T q_(1..n) = J^T r (the
// gradient) and J'^T J' = R^T R = J^T J (the Gauss-Newton matrix): the
// solver's steps are those of the full block up to rounding, and its
// linear algebra costs O(n^2) per scenario.
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>

#include <vector>

namespace lcform::tuning {

/// Whether a block of m residuals in n parameters is reduced (it has more rows than its reduction).
inline bool reducible(int m, int n) { return m > n + 1; }

/// What a reduction works in (the factorisation and Q^T r, each m long): kept
/// by the caller from one evaluation to the next, a block of the same size
/// reuses its memory instead of faulting in megabytes of fresh pages.
struct BlockReduction {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr;
  Eigen::VectorXd q;
};

/// r (m values) and its Jacobian (m x n, row-major) -> r' (n + 1 values) and
/// J' ((n + 1) x n, row-major), as above. Non-finite input gives non-finite output.
/// `work`: where to factorise (a local one when null).
void reduce_block(const std::vector<double>& r, const std::vector<double>& jacobian, int n,
                  std::vector<double>* reduced_r, std::vector<double>* reduced_jacobian,
                  BlockReduction* work = nullptr);

/// The block's cost without its Jacobian: r' = [|r|, 0, ..., 0] (n + 1 values).
void reduce_residuals(const std::vector<double>& r, int n, std::vector<double>* reduced_r);

}  // namespace lcform::tuning
