/// @file numdiff.h
/// @brief Central finite differences, the library's check of every analytic Jacobian.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>

#include <Eigen/Core>

namespace ascent_planner {

/// Jacobian of f at x by central differences with step h_i = rel_step * max(|x_i|, 1).
inline Eigen::MatrixXd finiteDifferenceJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                                const Eigen::VectorXd& x, double rel_step = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = rel_step * std::max(std::abs(x(i)), 1.0);
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    J.col(i) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return J;
}

/// Result of comparing an analytic Jacobian to finite differences.
struct JacobianComparison {
  double max_abs_error = 0.0;
  /// max |A - FD| / (|FD| + floor) over all entries: the figure tests bound.
  double max_rel_error = 0.0;
};

/// Compares analytic J with the finite-difference Jacobian of f at x. Each entry's error is taken
/// relative to max(|FD_ij|, 1e-3 * max_j |FD_ij|): entries far below their row's scale are judged
/// against that scale, where finite-difference round-off would otherwise dominate.
inline JacobianComparison compareJacobian(const Eigen::MatrixXd& analytic,
                                          const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                          const Eigen::VectorXd& x, double rel_step = 1e-6) {
  const Eigen::MatrixXd fd = finiteDifferenceJacobian(f, x, rel_step);
  JacobianComparison c;
  const double scale = std::max(fd.cwiseAbs().maxCoeff(), 1e-300);
  for (Eigen::Index i = 0; i < fd.rows(); ++i) {
    const double row_scale = std::max(fd.row(i).cwiseAbs().maxCoeff(), 1e-12 * scale);
    for (Eigen::Index j = 0; j < fd.cols(); ++j) {
      const double err = std::abs(analytic(i, j) - fd(i, j));
      c.max_abs_error = std::max(c.max_abs_error, err);
      c.max_rel_error = std::max(c.max_rel_error, err / std::max(std::abs(fd(i, j)), 1e-3 * row_scale));
    }
  }
  return c;
}

}  // namespace ascent_planner
