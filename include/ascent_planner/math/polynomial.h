/// @file polynomial.h
/// @brief Polynomials in ascending powers, by Horner's rule: the one evaluator of the lift and drag
///        quartics (Eq. 10) and the jet-stream septics (Eq. 16).
#pragma once

#include <array>
#include <cstddef>

namespace ascent_planner {

/// c[0] + c[1] x + ... + c[N-1] x^(N-1) for any scalar type S (double or an Eigen AutoDiff scalar,
/// so that the equations of motion differentiate through the same code).
template <typename S, std::size_t N>
S polynomial(const std::array<double, N>& c, const S& x) {
  S v = S(c[N - 1]);
  for (std::size_t k = N - 1; k-- > 0;) v = v * x + c[k];
  return v;
}

/// Value and first two derivatives of a polynomial at x.
struct PolynomialSample {
  double value = 0.0;
  double d1 = 0.0;
  double d2 = 0.0;
};

/// The same polynomial with its first and second derivatives (Horner on the derivatives).
template <std::size_t N>
PolynomialSample polynomialWithDerivatives(const std::array<double, N>& c, double x) {
  PolynomialSample s;
  for (std::size_t k = N; k-- > 0;) {
    s.d2 = s.d2 * x + 2.0 * s.d1;
    s.d1 = s.d1 * x + s.value;
    s.value = s.value * x + c[k];
  }
  return s;
}

}  // namespace ascent_planner
