// SPDX-License-Identifier: BSD-3-Clause
/// @file state_space.hpp
/// Continuous-time state-space models and their exact ZOH discretization.
#pragma once

#include <string>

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

/// How a sampled-data block assumes its input behaves between two samples.
///  - kZoh: held constant over the period (exact for a plant driven by a held u);
///  - kFoh: linear between the samples ("triangle hold", Franklin-Powell): exact for a smooth
///    sampled signal up to O(Ts^2), e.g. the error e fed to a controller. For a filtered
///    derivative K_d s/(tau s + 1) the ZOH of e acts like K_d (1 + Ts/(2 tau)) on a ramp; the
///    FOH gives K_d.
enum class Hold { kZoh, kFoh };
/// "zoh" / "foh".
const char* holdName(Hold h);
/// The Hold named "zoh" or "foh". @throws Error (expected zoh or foh) otherwise.
Hold parseHoldName(const std::string& s);

/// The triangle-hold equivalent. With x_{k+1} = Phi x_k + G1 u_k + G2 (u_{k+1} - u_k),
/// G1 = int_0^Ts e^{A s} ds B, G2 = (1/Ts) int_0^Ts e^{A s} (Ts - s) ds B, and the state
/// xi_k = x_k - G2 u_k, the block is causal: xi_{k+1} = Phi xi_k + (G1 + (Phi - I) G2) u_k,
/// y_k = C xi_k + (D + C G2) u_k. `G2` maps u_k to x_k - xi_k. @pre Ts > 0.
struct FohDiscretization {
  DiscreteStateSpace d;  ///< in the xi coordinates
  Mat G2;
};
FohDiscretization discretizeFoh(const StateSpace& ss, double Ts);

/// Matrix exponential (scaling and squaring with a Padé(13) approximant).
Mat expm(const Mat& M);

}  // namespace fel
