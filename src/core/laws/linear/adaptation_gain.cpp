// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/linear/adaptation_gain.hpp"
#include "feedback_error_learning/core/lti/gemv.hpp"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

namespace fel {

std::string gainTypeName(GainType g) {
  switch (g) {
    case GainType::kFixed: return "fixed";
    case GainType::kVariable: return "variable";
    case GainType::kForgetting: return "forgetting";
  }
  return "fixed";
}

GainType parseGainType(const std::string& s) {
  if (s == "fixed") return GainType::kFixed;
  if (s == "variable") return GainType::kVariable;
  if (s == "forgetting") return GainType::kForgetting;
  throw Error("gain", "unknown gain type '" + s + "' (expected fixed, variable or forgetting)");
}

namespace {
// The ranges of the run-time gains, used by validate() and reported by gains().
constexpr double kInf = std::numeric_limits<double>::infinity();
const GainRange kAlphaRange{0.0, kInf, true, false};
const GainRange kSigmaRange{0.0, kInf, true, false};
const GainRange kLambdaRange{0.0, kInf, false, false};
}  // namespace

// ---------------------------------------------------------------------------------------------
// ThetaStructure
// ---------------------------------------------------------------------------------------------
ThetaStructure ThetaStructure::full(int m, int k) {
  ThetaStructure s;
  s.rows = m;
  s.cols = k;
  s.params = m * k;
  s.index.resize(static_cast<size_t>(m * k));
  for (int i = 0; i < m * k; ++i) s.index[static_cast<size_t>(i)] = i;
  return s;
}

ThetaStructure ThetaStructure::kroneckerTied(int m, int k, int c0, int nu) {
  require(m > 0 && nu >= 0 && c0 >= 0 && c0 + m * nu <= k, "theta structure: G block out of range");
  ThetaStructure s;
  s.rows = m;
  s.cols = k;
  s.index.assign(static_cast<size_t>(m * k), -1);
  int p = 0;
  for (int j = 0; j < k; ++j) {
    const bool in_g = j >= c0 && j < c0 + m * nu;
    if (in_g) continue;
    for (int i = 0; i < m; ++i) s.index[static_cast<size_t>(j * m + i)] = p++;
  }
  // G = I_m ⊗ Ḡ: row i, column c0 + i nu + l is Ḡ_l; the other entries of the block are zero.
  for (int l = 0; l < nu; ++l) {
    for (int i = 0; i < m; ++i) s.index[static_cast<size_t>((c0 + i * nu + l) * m + i)] = p;
    ++p;
  }
  s.params = p;
  return s;
}

Vec ThetaStructure::toParams(const Mat& theta) const {
  require(theta.rows() == rows && theta.cols() == cols, "theta structure: wrong size");
  Vec ps = Vec::Zero(params);
  std::vector<bool> seen(static_cast<size_t>(params), false);
  const double tol = 1e-12 * std::max(1.0, theta.cwiseAbs().maxCoeff());
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) {
      const int q = index[static_cast<size_t>(j * rows + i)];
      const double v = theta(i, j);
      if (q < 0) {
        requireKey(std::abs(v) <= tol, "theta0",
                   "entry (" + std::to_string(i) + ", " + std::to_string(j) +
                       ") must be 0 in the tied structure G = I_m ⊗ Ḡ (g_structure: tied)");
        continue;
      }
      const auto uq = static_cast<size_t>(q);
      if (seen[uq]) {
        requireKey(std::abs(v - ps(q)) <= tol, "theta0",
                   "entry (" + std::to_string(i) + ", " + std::to_string(j) +
                       ") must equal the other diagonal blocks of G = I_m ⊗ Ḡ (g_structure: tied)");
        continue;
      }
      seen[uq] = true;
      ps(q) = v;
    }
  }
  return ps;
}

void ThetaStructure::toTheta(const Eigen::Ref<const Vec>& ps, Mat& theta) const {
  theta.resize(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) {
      const int q = index[static_cast<size_t>(j * rows + i)];
      theta(i, j) = q < 0 ? 0.0 : ps(q);
    }
}

// ---------------------------------------------------------------------------------------------
// AdaptationGain: sampled time
// ---------------------------------------------------------------------------------------------
namespace {
/// M += (s u) v^T for the column-major rows x cols M, entry by entry as Eigen's outer product
/// `M.noalias() += (s * u) * v.transpose()` does it (M(i, j) += v_j (s u_i)): the same numbers
/// without its dynamic-size dispatch.
inline void addOuter(double* M, int rows, double s, const double* u, int cols, const double* v) {
  if (rows == 1) {  // one row (SISO): the same products without the column loop's inner loop
    const double su = s * u[0];
    for (int j = 0; j < cols; ++j) M[j] += v[j] * su;
    return;
  }
  for (int j = 0; j < cols; ++j) {
    double* col = M + static_cast<std::ptrdiff_t>(j) * rows;
    const double vj = v[j];
    for (int i = 0; i < rows; ++i) col[i] += vj * (s * u[i]);
  }
}
/// M -= (s u) v^T, as `M.noalias() -= (s * u) * v.transpose()`.
inline void subOuter(double* M, int rows, double s, const double* u, int cols, const double* v) {
  for (int j = 0; j < cols; ++j) {
    double* col = M + static_cast<std::ptrdiff_t>(j) * rows;
    const double vj = v[j];
    for (int i = 0; i < rows; ++i) col[i] -= vj * (s * u[i]);
  }
}
/// The variable gain's per-step products at a fixed size K (the thesis's regressors have 3 to 8
/// entries), fully unrolled: M (K x K) += or -= (s u) u^T as addOuter / subOuter do it
/// (M(i, j) +-= u_j (s u_i), s u_i taken once per i: the same number each time); g = P x is
/// detail::gemvColumns of that size (each row summed in column order from 0). The same operations
/// in the same order as the loops, so the same numbers; only the loop control and the repeated
/// products go.
///
/// Why not the symmetric form (one triangle as s (u_i u_j), copied to the other): it was
/// measured, and is worse. On the coupled carts with the forgetting gain at lambda = 0.3 its
/// input left the solve of every step by up to 4.9 after the plant change (this form: 0.02),
/// because with forgetting P winds up in the directions the regressor no longer excites, and
/// there the two roundings part quickly.
template <int K, bool kSub>
void squareOuterK(double* M, double s, const double* u) {
  double su[K];
#pragma GCC unroll 8
  for (int i = 0; i < K; ++i) su[i] = s * u[i];
#pragma GCC unroll 8
  for (int j = 0; j < K; ++j) {
    double* col = M + j * K;
    const double uj = u[j];
    // Two entries per instruction (GCC's vector extension): the same products and sums lane by
    // lane.
    typedef double V2 __attribute__((vector_size(16)));
    const V2 ujv = {uj, uj};
#pragma GCC unroll 4
    for (int i = 0; i + 1 < K; i += 2) {
      V2 sv, c;
      std::memcpy(&sv, su + i, sizeof sv);
      std::memcpy(&c, col + i, sizeof c);
      const V2 p = ujv * sv;
      c = kSub ? c - p : c + p;
      std::memcpy(col + i, &c, sizeof c);
    }
    if (K % 2) {
      if (kSub) col[K - 1] -= uj * su[K - 1];
      else col[K - 1] += uj * su[K - 1];
    }
  }
}
using SquareOuterFn = void (*)(double*, double, const double*);
using GemvFn = void (*)(const double*, int, const double*, double*);
constexpr int kFixedMax = 8;
constexpr SquareOuterFn kAddOuter[kFixedMax + 1] = {
    nullptr, squareOuterK<1, false>, squareOuterK<2, false>, squareOuterK<3, false>, squareOuterK<4, false>,
    squareOuterK<5, false>, squareOuterK<6, false>, squareOuterK<7, false>, squareOuterK<8, false>};
constexpr SquareOuterFn kSubOuter[kFixedMax + 1] = {
    nullptr, squareOuterK<1, true>, squareOuterK<2, true>, squareOuterK<3, true>, squareOuterK<4, true>,
    squareOuterK<5, true>, squareOuterK<6, true>, squareOuterK<7, true>, squareOuterK<8, true>};
constexpr GemvFn kGemv[kFixedMax + 1] = {
    nullptr, detail::gemvColumns<1, false>, detail::gemvColumns<2, false>, detail::gemvColumns<3, false>,
    detail::gemvColumns<4, false>, detail::gemvColumns<5, false>, detail::gemvColumns<6, false>,
    detail::gemvColumns<7, false>, detail::gemvColumns<8, false>};
/// M += (s u) u^T or M -= (s u) u^T for the n x n M.
inline void addSquareOuter(double* M, int n, double s, const double* u) {
  if (n >= 1 && n <= kFixedMax) kAddOuter[n](M, s, u);
  else addOuter(M, n, s, u, n, u);
}
inline void subSquareOuter(double* M, int n, double s, const double* u) {
  if (n >= 1 && n <= kFixedMax) kSubOuter[n](M, s, u);
  else subOuter(M, n, s, u, n, u);
}
}  // namespace

void AdaptationGain::Params::validate() const {
  switch (type) {
    case GainType::kFixed:
      requireKey(kAlphaRange.contains(alpha), "alpha", "must be > 0");
      break;
    case GainType::kForgetting:
      requireKey(kLambdaRange.contains(lambda), "lambda", "must be >= 0 [1/s]");
      [[fallthrough]];
    case GainType::kVariable:
      requireKey(kSigmaRange.contains(sigma), "sigma", "must be > 0");
      requireKey(resync_steps >= 1, "resync_steps", "must be >= 1");
      break;
  }
}

std::vector<TunableGain> AdaptationGain::Params::gains() const {
  switch (type) {
    case GainType::kFixed:
      return {{"alpha", alpha, kAlphaRange, "fixed learning rate alpha [1/(signal^2 s)]"}};
    case GainType::kVariable:
      return {{"sigma", sigma, kSigmaRange, "initial gain Z(0) = sigma I (acts from the next reset)"}};
    case GainType::kForgetting:
      return {{"sigma", sigma, kSigmaRange, "initial gain Z(0) = sigma I (acts from the next reset)"},
              {"lambda", lambda, kLambdaRange, "forgetting rate lambda [1/s]"}};
  }
  return {};
}

void AdaptationGain::Params::setGain(const std::string& name, double value) {
  Params p = *this;
  bool known = false;
  for (const auto& g : gains()) known = known || g.name == name;
  if (!known) {
    std::string list;
    for (const auto& g : gains()) list += (list.empty() ? "" : ", ") + g.name;
    throw Error(name, "the " + gainTypeName(type) + " gain has no run-time gain '" + name + "' (gains: " + list + ")");
  }
  if (name == "alpha") p.alpha = value;
  if (name == "sigma") p.sigma = value;
  if (name == "lambda") p.lambda = value;
  p.validate();
  *this = p;
}

void AdaptationGain::setParams(const Params& p) {
  require(p.type == p_.type, "gain: the gain type is not changed at run time (" + gainTypeName(p_.type) +
                                 " -> " + gainTypeName(p.type) + ")");
  p.validate();
  p_ = p;
}

AdaptationGain::AdaptationGain(Params p) : p_(p) { p_.validate(); }

void AdaptationGain::setStructure(ThetaStructure s) {
  structured_ = !s.isFull();
  s_ = std::move(s);
}

void AdaptationGain::reset(const Mat& theta0) {
  const int m = static_cast<int>(theta0.rows()), k = static_cast<int>(theta0.cols());
  if (!structured_ || s_.rows != m || s_.cols != k) {
    structured_ = false;
    s_ = ThetaStructure::full(m, k);
  }
  if (structured_) ps_ = s_.toParams(theta0);
  since_resync_ = 0;
  if (!hasInformation()) {
    A_.resize(0, 0);
    B_.resize(0, 0);
    return;
  }
  if (structured_) {
    A_ = Mat::Identity(s_.params, s_.params) / p_.sigma;
    B_ = ps_.transpose() / p_.sigma;
    ldlt_ = Eigen::LDLT<Mat>(s_.params);  // sized for resync()
    return;
  }
  A_ = Mat::Identity(k, k) / p_.sigma;
  B_ = theta0 / p_.sigma;
  P_ = Mat::Identity(k, k) * p_.sigma;
  ldlt_ = Eigen::LDLT<Mat>(k);  // sized for resync()
}

void AdaptationGain::resync(Mat& theta) {
  ldlt_.compute(A_);  // into the storage of the last one: no allocation once sized
  if (structured_) {
    ps_ = ldlt_.solve(B_.transpose());
    s_.toTheta(ps_, theta);
    since_resync_ = 0;
    return;
  }
  P_ = ldlt_.solve(Mat::Identity(A_.rows(), A_.cols()));
  // Solved straight into Theta^T: no temporary, and the same numbers as the former
  // theta = solve(B^T).transpose() (solving into a k x m buffer and transposing it is not).
  theta.transpose() = ldlt_.solve(B_.transpose());
  since_resync_ = 0;
}

void AdaptationGain::gradientStep(Mat& theta, const Vec& teach, const Vec& xi, double Ts) const {
  // theta += ((alpha Ts) teach) xi^T, entry by entry as Eigen's outer product (addOuter).
  addOuter(theta.data(), static_cast<int>(teach.size()), p_.alpha * Ts, teach.data(), static_cast<int>(xi.size()),
           xi.data());
}

void AdaptationGain::structuredRegressor(const Eigen::Ref<const Vec>& xit) const {
  // Phi(q, i) = d (Theta xi~)_i / d theta_q = sum of xi~_j over the entries (i, j) of q.
  phi_.setZero(s_.params, s_.rows);
  for (int j = 0; j < s_.cols; ++j)
    for (int i = 0; i < s_.rows; ++i) {
      const int q = s_.index[static_cast<size_t>(j * s_.rows + i)];
      if (q >= 0) phi_(q, i) += xit(j);
    }
}

void AdaptationGain::errorModelStep(Mat& theta, const Vec& eps, const Eigen::Ref<const Vec>& target,
                                    const Eigen::Ref<const Vec>& xit, double Ts) {
  if (structured_) {
    structuredRegressor(xit);
    if (p_.type == GainType::kFixed) {
      // theta_s' = alpha Phi (t - Phi^T theta_s) with Phi held: exactly
      // theta_s += Phi M^-1 (I - exp(-alpha M Ts)) eps, M = Phi^T Phi (m x m, eigen-decomposed).
      const Mat M = phi_.transpose() * phi_;
      const Eigen::SelfAdjointEigenSolver<Mat> es(M);
      Vec g(M.rows());
      for (int i = 0; i < M.rows(); ++i) {
        const double l = es.eigenvalues()(i);
        g(i) = l > 1e-300 ? -std::expm1(-p_.alpha * l * Ts) / l : p_.alpha * Ts;
      }
      ps_ += phi_ * (es.eigenvectors() * (g.asDiagonal() * (es.eigenvectors().transpose() * eps)));
      s_.toTheta(ps_, theta);
      return;
    }
    double a = 1.0, wgt = Ts;
    if (p_.type == GainType::kForgetting && p_.lambda > 0.0) {
      a = std::exp(-p_.lambda * Ts);
      wgt = -std::expm1(-p_.lambda * Ts) / p_.lambda;
    }
    // The information form in theta_s (Theta tied, so no shared-row shortcut): solve each step.
    A_ *= a;
    B_ *= a;
    A_.noalias() += (wgt * phi_) * phi_.transpose();
    B_.noalias() += (wgt * target.transpose()) * phi_.transpose();
    resync(theta);
    return;
  }
  if (p_.type == GainType::kFixed) {
    // Exact over the period with xi~ held: along xi~, eps decays as exp(-alpha |xi~|^2 t).
    const double n2 = xit.squaredNorm();
    const double g = n2 > 1e-300 ? -std::expm1(-p_.alpha * n2 * Ts) / n2 : p_.alpha * Ts;
    // theta += (g eps) xi~^T
    addOuter(theta.data(), static_cast<int>(eps.size()), g, eps.data(), static_cast<int>(xit.size()), xit.data());
    return;
  }
  double a = 1.0, wgt = Ts;
  if (p_.type == GainType::kForgetting && p_.lambda > 0.0) {
    a = std::exp(-p_.lambda * Ts);
    wgt = -std::expm1(-p_.lambda * Ts) / p_.lambda;
  }
  // Information form (exactly (72)-(73)): A <- a A + w xi~ xi~^T, B <- a B + w t xi~^T.
  if (a != 1.0) {
    A_ *= a;
    B_ *= a;
  }
  const int k = static_cast<int>(xit.size()), m = static_cast<int>(target.size());
  const double* x = xit.data();
  addSquareOuter(A_.data(), k, wgt, x);
  addOuter(B_.data(), m, wgt, target.data(), k, x);
  if (++since_resync_ >= p_.resync_steps) {
    // Theta = B A^{-1}; A is symmetric positive definite (sigma^-1 I + Gram), so LDLT.
    resync(theta);
    return;
  }
  // Sherman–Morrison: with c = w / a, P_{k+1} = (P - c g g^T / (1 + c xi~^T g)) / a, g = P xi~,
  // and P_{k+1} xi~ = g / (a (1 + c xi~^T g)); Theta_{k+1} = Theta_k + w eps xi~^T P_{k+1}.
  g_.resize(k);
  double* g = g_.data();
  const double* P = P_.data();
  if (k >= 1 && k <= kFixedMax) {
    kGemv[k](P, k, x, g);
  } else {
    for (int i = 0; i < k; ++i) {  // g = P xi~ as Eigen's gemv: each row summed in column order from 0
      double v = 0.0;
      for (int j = 0; j < k; ++j) v += P[i + j * k] * x[j];
      g[i] = v;
    }
  }
  const double c = wgt / a;
  const double d = 1.0 + c * xit.dot(g_);
  subSquareOuter(P_.data(), k, c / d, g);
  if (a != 1.0) P_ /= a;
  addOuter(theta.data(), m, wgt / (a * d), eps.data(), k, g);
}

void AdaptationGain::setInformation(const Mat& A, const Mat& B, Mat& theta) {
  A_ = A;
  B_ = B;
  resync(theta);
}

void AdaptationGain::followTheta(Mat& theta) {
  if (structured_) {
    try {
      ps_ = s_.toParams(theta);
    } catch (const Error& e) {
      throw Error("theta", e.detail());
    }
    if (hasInformation()) B_ = ps_.transpose() * A_;
    s_.toTheta(ps_, theta);
    return;
  }
  if (!hasInformation()) return;
  B_ = theta * A_;  // keep Theta = B A^{-1}
  resync(theta);
}

void AdaptationGain::saveState(const StateWriter& w) const {
  StateWriter o = w;
  o.mat("A", A_);
  o.mat("B", B_);
  o.mat("P", P_);
  o.vec("theta_s", ps_);
  o.scalar("since_resync", since_resync_);
}

void AdaptationGain::loadState(const StateReader& r) {
  A_ = r.mat("A", A_.rows(), A_.cols());
  B_ = r.mat("B", B_.rows(), B_.cols());
  P_ = r.mat("P", P_.rows(), P_.cols());
  ps_ = r.vec("theta_s", ps_.size());
  since_resync_ = static_cast<int>(r.scalar("since_resync"));
}

}  // namespace fel
