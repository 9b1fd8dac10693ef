// Reducing a least-squares block (least_squares_block.hpp).
#include "least_squares_block.hpp"

#include <Eigen/Householder>

#include <cmath>

namespace lcform::tuning {

void reduce_block(const std::vector<double>& r, const std::vector<double>& jacobian, int n,
                  std::vector<double>* reduced_r, std::vector<double>* reduced_jacobian, BlockReduction* work) {
  BlockReduction local;
  BlockReduction& w = work != nullptr ? *work : local;
  const Eigen::Index m = static_cast<Eigen::Index>(r.size());
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  w.qr.compute(Eigen::Map<const RowMajor>(jacobian.data(), m, n));
  w.q = Eigen::Map<const Eigen::VectorXd>(r.data(), m);
  w.q.applyOnTheLeft(w.qr.householderQ().transpose());
  const Eigen::VectorXd& q = w.q;
  const auto un = static_cast<std::size_t>(n);
  reduced_r->assign(un + 1, 0.0);
  reduced_jacobian->assign((un + 1) * un, 0.0);
  for (int k = 0; k < n; ++k) {
    (*reduced_r)[static_cast<std::size_t>(k)] = q[k];
    for (int c = k; c < n; ++c) (*reduced_jacobian)[static_cast<std::size_t>(k) * un + static_cast<std::size_t>(c)] = w.qr.matrixQR()(k, c);
  }
  // What no step can remove: the part of r orthogonal to J's columns.
  (*reduced_r)[un] = q.tail(m - n).norm();
}

void reduce_residuals(const std::vector<double>& r, int n, std::vector<double>* reduced_r) {
  double sum = 0.0;
  for (double v : r) sum += v * v;
  reduced_r->assign(static_cast<std::size_t>(n) + 1, 0.0);
  (*reduced_r)[0] = std::sqrt(sum);
}

}  // namespace lcform::tuning
