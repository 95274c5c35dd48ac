// SPDX-License-Identifier: BSD-3-Clause
/// @file inverse_model.hpp
/// LTI algebra for the true values of the linear FEL laws: state space -> transfer matrix, the
/// unity-feedback closed loop, and the inverse models the learned feedforward must equal.
#pragma once

#include <complex>
#include <functional>

#include "feedback_error_learning/core/lti/state_space.hpp"
#include "feedback_error_learning/core/lti/transfer_function.hpp"

namespace fel {

using CMat = Eigen::MatrixXcd;

/// A frozen-parameter transfer-function view used for the true values and the identity check.
struct InverseModel {
  /// The inverse the learned FF must equal: P^{-1}(s) (FEL) or P~^{-1}(s) (VFEL), m x m.
  std::function<CMat(std::complex<double>)> inverse;
  /// Polynomial part M(s) of P^{-1} (pit_fel only; P^{-1} = M + strictly proper).
  std::function<CMat(std::complex<double>)> polynomial_part;
};

/// SISO entries of C (sI - A)^{-1} B + D as transfer functions (Faddeev–LeVerrier).
TfMatrix ssToTf(const StateSpace& ss);
/// Unity negative feedback of P K in series with nothing: P~ = (I + P K)^{-1} P K as a state
/// space (plant first in the state vector). @pre sizes fit.
StateSpace closedLoop(const StateSpace& plant, const StateSpace& controller);
/// Inverse model of P (FEL laws): P^{-1}(s) from the TF matrix and its polynomial part.
/// @throws Error if P is not square or not invertible at the sample points.
InverseModel plantInverseModel(const TfMatrix& P);
/// Inverse model of the closed loop P~ = (I + P K)^{-1} P K (VFEL): P~^{-1} = (P K)^{-1} + I,
/// evaluated pointwise (no polynomial part).
InverseModel closedLoopInverseModel(const TfMatrix& P, const TfMatrix& K);

}  // namespace fel
