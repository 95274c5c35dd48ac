// SPDX-License-Identifier: BSD-3-Clause
/// @file state_space.hpp
/// Continuous-time state-space models and their exact ZOH discretization.
#pragma once

#include "feedback_error_learning/core/types.hpp"

namespace fel {

/// x' = A x + B u, y = C x + D u.
struct StateSpace {
  Mat A, B, C, D;

  int numStates() const { return static_cast<int>(A.rows()); }
  int numInputs() const { return static_cast<int>(B.cols()); }
  int numOutputs() const { return static_cast<int>(C.rows()); }
  /// @throws Error if the matrix sizes are inconsistent (names the matrix).
  void validate() const;
  /// A static gain y = D u (no states).
  static StateSpace gain(const Mat& D);
  /// Series connection: first `a`, then `b` (u -> a -> b -> y).
  static StateSpace series(const StateSpace& a, const StateSpace& b);
  /// Block-diagonal (parallel, independent channels) connection.
  static StateSpace append(const StateSpace& a, const StateSpace& b);
  /// Eigenvalues of A.
  Eigen::VectorXcd poles() const;
  bool isStable() const;
  /// Steady-state gain -C A^{-1} B + D. @throws Error when A is singular.
  Mat dcGain() const;
};

/// Discrete-time model x[k+1] = Ad x[k] + Bd u[k], y[k] = C x[k] + D u[k].
struct DiscreteStateSpace {
  Mat Ad, Bd, C, D;
  double Ts = 0.0;
};

/// Exact zero-order-hold discretization through the matrix exponential of
/// [[A, B], [0, 0]] Ts: Ad = e^{A Ts}, Bd = int_0^Ts e^{A t} dt B. @pre Ts > 0.
DiscreteStateSpace discretizeZoh(const StateSpace& ss, double Ts);

/// Matrix exponential (scaling and squaring with a Padé(13) approximant).
Mat expm(const Mat& M);

}  // namespace fel
