// SPDX-License-Identifier: BSD-3-Clause
/// @file network.hpp
/// The three-layer bipolar-sigmoid network of Morita (2022), Ch. 3.2 and 5.2, trained by
/// steepest descent with momentum on the feedback-error-learning cost.
///
/// Forward pass (no biases in the thesis; biases optional):
///   y = f(W x~),  z = f(V y~),   f(s) = 2/(1 + e^{-s}) - 1 = tanh(s/2),  f' = (1 - f^2)/2,
/// where x~ = [x; 1] and y~ = [y; 1] when the hidden / output bias is enabled.
///
/// FEL cost (3.5): E = 1/2 sum_k (z_k - u_k)^2 with the teaching signal u = u_fb + z, so
/// z - u = -u_fb and the teaching error is the feedback controller's output u_fb:
///   dE/dV = delta1 y~^T,    delta1 = -1/2 u_fb (1 - z^2)                       (3.12)
///   dE/dW = delta2 x~^T,    delta2 = (V^T delta1) .* 1/2 (1 - y^2)             (3.13)
/// Update (5.1)-(5.4): dV <- -eta dE/dV + alpha dV; V += dV; the same for W. The gradient of W
/// uses V before this update (standard back-propagation; the thesis is silent).
///
/// Initialisation (Ch. 5.2, Fig. 5.1 text): V, dV, W = 0 and dW random, from a seeded generator:
/// dW = init_dw_scale * U[0, 1) (MATLAB rand scaled; scale is our choice, see
/// doc/reproduction/morita.md, 'Choices where the thesis is silent'). The first update then
/// gives W = alpha dW (since V = 0 the gradient of W vanishes), which breaks symmetry.
#pragma once

#include <cstdint>
#include <map>
#include <random>
#include <string>

#include "feedback_error_learning/core/laws/parameter_fill.hpp"
#include "feedback_error_learning/core/types.hpp"

namespace fel {

class BipolarNetwork {
 public:
  struct Params {
    int inputs = 3;
    int hidden = 10;
    int outputs = 1;
    bool hidden_bias = false;  ///< thesis: no biases
    bool output_bias = false;
    double init_dw_scale = 700.0;  ///< dW(0) = scale * U[0,1) (issue #5 starting point)
    double init_dw_offset = 0.0;   ///< dW(0) = offset + scale * U[0,1), e.g. -scale/2 for symmetric
    double init_w_scale = 0.0;     ///< optional W(0) = init_w_scale * U[-1,1) (thesis: 0)
    std::uint64_t seed = 1;
    void validate() const;
  };

  BipolarNetwork() = default;
  explicit BipolarNetwork(const Params& p);

  static double f(double s) { return std::tanh(0.5 * s); }

  /// Hidden activations y and outputs z for input x. @pre x.size() == inputs.
  void forward(const Vec& x, Vec& y, Vec& z) const;
  Vec output(const Vec& x) const;
  /// output() into z (no allocation once z and the network's buffers are sized).
  void outputInto(const Vec& x, Vec& z) const;
  /// Gradients of E = 1/2 |z - t|^2 where the teaching error is u_fb = t - z at this x.
  void gradient(const Vec& x, const Vec& u_fb, Mat& gW, Mat& gV) const;
  /// One momentum step (5.1)-(5.4) with teaching error u_fb at input x.
  /// Allocation-free once the buffers are sized (the per-step path of the NN laws).
  void step(const Vec& x, const Vec& u_fb, double eta, double alpha);

  const Params& params() const { return p_; }
  const Mat& W() const { return W_; }
  const Mat& V() const { return V_; }
  const Mat& dW() const { return dW_; }
  const Mat& dV() const { return dV_; }
  void setV(const Mat& v);
  void zeroV() { V_.setZero(); }
  void zeroDV() { dV_.setZero(); }

  /// Blocks "W" (hidden x in[+1]), "V" (out x hidden[+1]), "dW", "dV", with `prefix`.
  std::map<std::string, Mat> blocks(const std::string& prefix = "") const;
  /// The same blocks offered to `f` (LearningLaw::parametersInto; no allocation).
  void offerBlocks(ParameterFill& f, std::string_view prefix) const;
  /// Sets the blocks present in `b` (with `prefix`); sizes are checked first, then nothing is
  /// changed on error. @throws Error naming the block. Returns how many blocks were used.
  int setBlocks(const std::map<std::string, Mat>& b, const std::string& prefix = "");

 private:
  /// x, or [x; 1] with a hidden bias, in the buffer xa_. @throws Error for a wrong size.
  const Vec& augmentInput(const Vec& x) const;
  Params p_;
  Mat W_, V_, dW_, dV_;
  // Per-step buffers (sized on first use; a network is used by one thread at a time).
  mutable Vec xa_, sh_, so_, y_, ya_, z_, delta1_, back_, delta2_;
  mutable Mat gW_, gV_;
};

/// Portable uniform [0, 1) from a 64-bit Mersenne twister (same numbers on every platform).
class UniformRng {
 public:
  explicit UniformRng(std::uint64_t seed);
  double next();

 private:
  std::mt19937_64 gen_;
};

/// Network inputs divided entrywise by `scale` (empty: unscaled).
Vec scaledInput(const Vec& raw, const Vec& scale);
/// An input scale is empty or has n entries, each > 0 and finite. @throws Error naming `name`.
void checkInputScale(const Vec& scale, int n, const std::string& name);

}  // namespace fel
