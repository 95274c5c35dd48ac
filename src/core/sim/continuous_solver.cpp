// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/sim/continuous_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <boost/numeric/odeint.hpp>
#include <boost/numeric/ublas/matrix.hpp>
#include <boost/numeric/ublas/vector.hpp>

namespace fel {

namespace odeint = boost::numeric::odeint;
namespace ublas = boost::numeric::ublas;

// ---------------------------------------------------------------------------------------------
// ContinuousParams
// ---------------------------------------------------------------------------------------------
void ContinuousParams::validate() const {
  requireKey(rel_tol > 0.0 && rel_tol < 1.0, "rel_tol", "must be in (0, 1)");
  requireKey(abs_tol > 0.0 && std::isfinite(abs_tol), "abs_tol", "must be > 0");
  requireKey(stiff_above > 0.0, "stiff_above", "must be > 0 [rad/s]");
  requireKey(max_step >= 0.0 && std::isfinite(max_step), "max_step", "must be >= 0 [s] (0: no limit)");
  requireKey(max_steps_per_sample >= 1, "max_steps_per_sample", "must be >= 1");
}

ContinuousParams::Stepper ContinuousParams::parseStepper(const std::string& s) {
  if (s == "auto") return Stepper::kAuto;
  if (s == "dopri5") return Stepper::kDopri5;
  if (s == "rosenbrock4") return Stepper::kRosenbrock4;
  throw Error("stepper", "unknown stepper '" + s + "' (expected auto, dopri5 or rosenbrock4)");
}

std::string ContinuousParams::stepperName(Stepper s) {
  switch (s) {
    case Stepper::kAuto: return "auto";
    case Stepper::kDopri5: return "dopri5";
    case Stepper::kRosenbrock4: return "rosenbrock4";
  }
  return "auto";
}

// ---------------------------------------------------------------------------------------------
// Jacobian
// ---------------------------------------------------------------------------------------------
namespace {
// Central differences: the loop's right-hand side is at most cubic in the state (bilinear
// in Theta and the filter states, Theta xi~ xi~^T for the fixed gain), so the truncation error
// is O(h^2) with a small constant; h ~ eps^(1/3) balances it against round-off.
double fdStep(double v) { return 6e-6 * std::max(std::abs(v), 1e-2); }
}  // namespace

namespace {
/// jacobian() with caller-owned buffers (no allocation once they are sized: the stiff
/// stepper's per-step path).
void jacobianInto(const OdeSystem& sys, double t, const Vec& x, Mat& J, Vec& xp, Vec& fp, Vec& fm) {
  const int n = sys.n;
  J.resize(n, n);
  xp = x;
  fp.resize(n);
  fm.resize(n);
  for (int j = 0; j < n; ++j) {
    const double h = fdStep(x(j));
    xp(j) = x(j) + h;
    sys.rhs(t, xp.data(), fp.data());
    xp(j) = x(j) - h;
    sys.rhs(t, xp.data(), fm.data());
    xp(j) = x(j);
    J.col(j) = (fp - fm) / (2.0 * h);
  }
}
}  // namespace

void ContinuousSolver::jacobian(const OdeSystem& sys, double t, const Vec& x, Mat& J) {
  Vec xp, fp, fm;
  jacobianInto(sys, t, x, J, xp, fp, fm);
}

double ContinuousSolver::fastestMode(const OdeSystem& sys, double t, const Vec& x) {
  Mat J;
  jacobian(sys, t, x, J);
  if (!J.allFinite() || J.size() == 0) return 0.0;
  const Eigen::EigenSolver<Mat> es(J, false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

// ---------------------------------------------------------------------------------------------
// The steppers
// ---------------------------------------------------------------------------------------------
namespace {

using DVec = std::vector<double>;
using UVec = ublas::vector<double>;
using UMat = ublas::matrix<double>;

/// Counts and forwards the evaluations; the time seen by the right-hand side never exceeds
/// the segment's end (a dense-output step is clamped to it anyway).
struct Counted {
  const OdeSystem* sys;
  SolverStats* stats;
  template <class S>
  void operator()(const S& x, S& dx, double t) const {
    ++stats->rhs_evaluations;
    sys->rhs(t, &x[0], &dx[0]);
  }
};

/// The Jacobian pair of rosenbrock4 (ublas types), by central differences; df/dt by a
/// difference quotient that does not reach past the segment's end.
struct Jacobi {
  const OdeSystem* sys;
  SolverStats* stats;
  double t_begin, t_end;
  Vec* xe;
  Mat* J;
  Vec* f1;
  Vec* f2;
  Vec* xp;
  void operator()(const UVec& x, UMat& jac, double t, UVec& dfdt) const {
    const int n = sys->n;
    for (int i = 0; i < n; ++i) (*xe)(i) = x[static_cast<size_t>(i)];
    jacobianInto(*sys, t, *xe, *J, *xp, *f1, *f2);
    stats->rhs_evaluations += 2ULL * static_cast<unsigned long long>(n);
    ++stats->jacobians;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) jac(static_cast<size_t>(i), static_cast<size_t>(j)) = (*J)(i, j);
    // An absolute step: the time dependence is r(t)'s (periods of seconds); t + h is exact
    // enough up to t ~ 1e4 s (an ulp of t is 2e-12 s there).
    const double h = 1e-5;
    const double ta = std::max(t - h, t_begin), tb = std::min(t + h, t_end);
    sys->rhs(ta, xe->data(), f1->data());
    sys->rhs(tb, xe->data(), f2->data());
    stats->rhs_evaluations += 2;
    const double dt = tb - ta;
    for (int i = 0; i < n; ++i) dfdt[static_cast<size_t>(i)] = dt > 0.0 ? ((*f2)(i) - (*f1)(i)) / dt : 0.0;
  }
};

using Dopri = odeint::runge_kutta_dopri5<DVec>;
using DopriDense = odeint::result_of::make_dense_output<Dopri>::type;
using Rosen = odeint::rosenbrock4<double>;
using RosenDense = odeint::result_of::make_dense_output<Rosen>::type;

template <class S>
bool finiteState(const S& x) {
  for (size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}

}  // namespace

struct ContinuousSolver::Impl {
  double dt = 0.0;  ///< the last step size (the next segment starts with it)
  DVec dx0, dx1;
  UVec ux0, ux1;
  Vec xe, f1, f2, xp;
  Mat J;
};

ContinuousSolver::ContinuousSolver(ContinuousParams p)
    : p_(p), stepper_(p.stepper), impl_(std::make_unique<Impl>()) {}

ContinuousSolver::~ContinuousSolver() = default;

namespace {

/// One segment with the dense-output stepper `d` whose state type is S; `step` advances it and
/// returns false when it failed.
template <class Dense, class S, class Step>
ContinuousSolver::Outcome runSegment(Dense& d, S& xs, S& xk, Vec& x, double t0, double t1,
                                     unsigned long long k0, unsigned long long k1, double Ts,
                                     double& dt, int max_steps, SolverStats& stats, double& failed_at,
                                     const ContinuousSolver::SampleFn& sample, const Step& step) {
  const auto n = static_cast<size_t>(x.size());
  for (size_t i = 0; i < n; ++i) xs[i] = x(static_cast<Eigen::Index>(i));
  const double span = t1 - t0;
  if (!(dt > 0.0)) dt = std::min(Ts, span);
  dt = std::min(dt, span);
  d.initialize(xs, t0, dt);
  Vec xv(x.size());
  auto toVec = [&](const S& s) {
    for (size_t i = 0; i < n; ++i) xv(static_cast<Eigen::Index>(i)) = s[i];
  };
  // Stepping until the stepper reaches `until` (<= t1), never past t1.
  int since_sample = 0;
  auto advanceTo = [&](double until) -> bool {
    while (d.current_time() < until) {
      const double now = d.current_time();
      if (now + d.current_time_step() > t1) {
        // Re-initialising keeps the state and clamps the step to the segment's end.
        S cur = d.current_state();
        d.initialize(cur, now, t1 - now);
      }
      failed_at = now;  // where a failure (also a thrown one) leaves the run
      if (++since_sample > max_steps) return false;
      if (!step(d)) return false;
      ++stats.steps;
      if (!finiteState(d.current_state())) {
        failed_at = d.current_time();
        return false;
      }
      // Floating point: a clamped step lands on t1 up to an ulp.
      if (t1 - d.current_time() <= 1e-12 * std::max(1.0, std::abs(t1))) break;
    }
    return true;
  };
  for (unsigned long long k = k0; k < k1; ++k) {
    const double tk = static_cast<double>(k) * Ts;
    if (tk <= t0) {
      toVec(d.current_state());
    } else {
      if (!advanceTo(std::min(tk, t1))) return ContinuousSolver::Outcome::kFailed;
      if (tk >= d.current_time()) {
        toVec(d.current_state());
      } else {
        d.calc_state(tk, xk);
        toVec(xk);
      }
    }
    since_sample = 0;
    if (!sample(k, tk, xv)) {
      x = xv;
      return ContinuousSolver::Outcome::kStopped;
    }
  }
  if (!advanceTo(t1)) return ContinuousSolver::Outcome::kFailed;
  dt = d.current_time_step();
  toVec(d.current_state());
  x = xv;
  return ContinuousSolver::Outcome::kDone;
}

}  // namespace

ContinuousSolver::Outcome ContinuousSolver::segment(const OdeSystem& sys, Vec& x, double t0,
                                                    double t1, unsigned long long k0,
                                                    unsigned long long k1, double Ts,
                                                    const SampleFn& sample) {
  require(x.size() == sys.n, "continuous solver: state has the wrong size");
  ++stats_.segments;
  if (stepper_ == ContinuousParams::Stepper::kAuto || stats_.stepper.empty()) {
    if (stats_.fastest_mode == 0.0) {
      stats_.fastest_mode = fastestMode(sys, t0, x);
      stats_.rhs_evaluations += 2ULL * static_cast<unsigned long long>(sys.n);
    }
    if (stepper_ == ContinuousParams::Stepper::kAuto)
      stepper_ = stats_.fastest_mode > p_.stiff_above ? ContinuousParams::Stepper::kRosenbrock4
                                                      : ContinuousParams::Stepper::kDopri5;
    stats_.stepper = ContinuousParams::stepperName(stepper_);
  }
  Impl& m = *impl_;
  const auto n = static_cast<size_t>(sys.n);
  try {
    if (stepper_ == ContinuousParams::Stepper::kDopri5) {
      DopriDense d = odeint::make_dense_output(p_.abs_tol, p_.rel_tol, p_.max_step, Dopri());
      m.dx0.resize(n);
      m.dx1.resize(n);
      const Counted f{&sys, &stats_};
      return runSegment(d, m.dx0, m.dx1, x, t0, t1, k0, k1, Ts, m.dt, p_.max_steps_per_sample, stats_,
                        failed_at_, sample, [&f](DopriDense& s) {
                          s.do_step(f);
                          return true;
                        });
    }
    RosenDense d = odeint::make_dense_output(p_.abs_tol, p_.rel_tol, p_.max_step, Rosen());
    m.ux0.resize(n);
    m.ux1.resize(n);
    m.xe.resize(sys.n);
    m.f1.resize(sys.n);
    m.f2.resize(sys.n);
    const Counted f{&sys, &stats_};
    const Jacobi jac{&sys, &stats_, t0, t1, &m.xe, &m.J, &m.f1, &m.f2, &m.xp};
    return runSegment(d, m.ux0, m.ux1, x, t0, t1, k0, k1, Ts, m.dt, p_.max_steps_per_sample, stats_,
                      failed_at_, sample, [&f, &jac](RosenDense& s) {
                        s.do_step(std::make_pair(f, jac));
                        return true;
                      });
  } catch (const odeint::odeint_error&) {
    // The step size could not be adjusted: no progress (a finite-time blow-up); failed_at_ is
    // the time the stepper had reached.
    return Outcome::kFailed;
  }
}

}  // namespace fel
