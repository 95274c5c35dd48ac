// SPDX-License-Identifier: BSD-3-Clause
// Unit tests of the LTI core: polynomials, transfer functions, realization, ZOH.
#include <gtest/gtest.h>

#include <cmath>

#include "feedback_error_learning/core/lti/lti_block.hpp"
#include "feedback_error_learning/core/plants/plant.hpp"
#include "feedback_error_learning/core/plants/lti_plant.hpp"

using namespace fel;

TEST(Polynomial, ArithmeticAndDivision) {
  const Polynomial a({1, 3, 2});  // (s+1)(s+2)
  const Polynomial b({1, 1});
  Polynomial q, r;
  a.divide(b, q, r);
  EXPECT_TRUE(Polynomial::near(q, Polynomial({1, 2})));
  EXPECT_TRUE(r.isZero() || std::abs(r.coeff(0)) < 1e-12);
  EXPECT_TRUE(Polynomial::near(b * Polynomial({1, 2}), a));
  EXPECT_DOUBLE_EQ(a(2.0), 12.0);
  EXPECT_TRUE(a.isHurwitz());
  EXPECT_FALSE(Polynomial({1, -1}).isHurwitz());
  EXPECT_THROW(a.divide(Polynomial(), q, r), Error);
  EXPECT_THROW(Polynomial({1, NAN}), Error);
}

TEST(Polynomial, RootsAndFromRoots) {
  const Polynomial p = Polynomial::fromRoots({{-1, 0}, {-2, 1}, {-2, -1}});
  EXPECT_TRUE(Polynomial::near(p, Polynomial({1, 5, 9, 5})));
  int found = 0;
  for (auto z : p.roots()) found += std::abs(z - std::complex<double>(-2, 1)) < 1e-9;
  EXPECT_EQ(found, 1);
}

TEST(TransferFunction, PropertiesAndRealization) {
  const TransferFunction g(Polynomial({1, 1}), Polynomial({1, 3, 3, 2}));
  EXPECT_EQ(g.relativeDegree(), 2);
  EXPECT_TRUE(g.isStable());
  EXPECT_TRUE(g.isMinimumPhase());
  EXPECT_DOUBLE_EQ(g.dcGain(), 0.5);
  const StateSpace ss = g.realize();
  // The realization's transfer function equals g at a few points.
  for (std::complex<double> s : {std::complex<double>(0.3, 1.0), std::complex<double>(2.0, -0.5)}) {
    const Eigen::MatrixXcd I = Eigen::MatrixXcd::Identity(3, 3);
    const Eigen::MatrixXcd G =
        ss.C.cast<std::complex<double>>() * (s * I - ss.A.cast<std::complex<double>>()).inverse() *
            ss.B.cast<std::complex<double>>() + ss.D.cast<std::complex<double>>();
    EXPECT_NEAR(std::abs(G(0, 0) - g(s)), 0.0, 1e-12);
  }
  EXPECT_THROW(TransferFunction(Polynomial({1, 0, 0}), Polynomial({1, 1})).realize(), Error);
  EXPECT_THROW(TransferFunction(Polynomial({1}), Polynomial()), Error);
}

TEST(TfMatrix, RealizationMatchesEntries) {
  TfMatrix P(2, 2);
  P(0, 0) = TransferFunction(Polynomial({1, 2}), Polynomial({1, 2, 2}));
  P(0, 1) = TransferFunction(Polynomial({-1, 0}), Polynomial({1, 2, 2}));
  P(1, 0) = TransferFunction(Polynomial({-1}), Polynomial({1, 2, 2}));
  P(1, 1) = TransferFunction(Polynomial({1, 1}), Polynomial({1, 2, 2}));
  const StateSpace ss = P.realize();
  const std::complex<double> s(0.7, 1.3);
  const int n = ss.numStates();
  const Eigen::MatrixXcd G = ss.C.cast<std::complex<double>>() *
                             (s * Eigen::MatrixXcd::Identity(n, n) - ss.A.cast<std::complex<double>>()).inverse() *
                             ss.B.cast<std::complex<double>>();
  EXPECT_LT((G - P(s)).norm(), 1e-12);
  EXPECT_EQ(P.rowRelativeDegrees(), (std::vector<int>{1, 1}));
}

namespace {
Eigen::MatrixXcd responseOf(const StateSpace& ss, std::complex<double> s) {
  const int n = ss.numStates();
  return ss.C.cast<std::complex<double>>() *
             (s * Eigen::MatrixXcd::Identity(n, n) - ss.A.cast<std::complex<double>>()).inverse() *
             ss.B.cast<std::complex<double>>() +
         ss.D.cast<std::complex<double>>();
}
}  // namespace

// The regressor blocks of the error-model laws: per column one form over the common
// denominator (here f ell of degree 4 and its divisor ell), with the same response as the
// per-entry realization and 4 states per column instead of 4 + 4 + 2 + 2 (+ 2).
TEST(TfMatrix, RealizationByColumnSharesTheDenominator) {
  const Polynomial f({1, 10, 25}), ell({1, 10, 25}), fl = f * ell;
  TfMatrix T(4, 2);
  T(0, 0) = TransferFunction(Polynomial({1}), fl);
  T(1, 0) = TransferFunction(Polynomial({1, 0}), fl);
  T(2, 0) = TransferFunction(Polynomial({1, 0, 0}), ell);  // biproper
  T(3, 0) = TransferFunction(Polynomial({2, 1}), ell);
  T(0, 1) = TransferFunction(Polynomial({1, 0}), fl);
  T(3, 1) = TransferFunction(Polynomial({1}), ell);
  const StateSpace a = T.realize(), b = T.realizeByColumn();
  EXPECT_EQ(b.numStates(), 8);
  EXPECT_GT(a.numStates(), b.numStates());
  for (const std::complex<double> s : {std::complex<double>(0.0, 0.5), {0.7, 1.3}, {-2.0, 9.0}, {4.0, 0.0}}) {
    EXPECT_LT((responseOf(b, s) - T(s)).norm(), 1e-10 * (1.0 + T(s).norm()));
    EXPECT_LT((responseOf(a, s) - T(s)).norm(), 1e-10 * (1.0 + T(s).norm()));
  }
  // Denominators that do not divide each other: the per-entry realization.
  TfMatrix U(2, 1);
  U(0, 0) = TransferFunction(Polynomial({1}), Polynomial({1, 1}));
  U(1, 0) = TransferFunction(Polynomial({1}), Polynomial({1, 3}));
  EXPECT_EQ(U.realizeByColumn().numStates(), 2);
  EXPECT_LT((responseOf(U.realizeByColumn(), {0.3, 0.4}) - U({0.3, 0.4})).norm(), 1e-12);
}

// Noguchi 4.4.3's plant: rows share a denominator, columns do not; the compact realization is
// the minimal 4-state one (poles 0, 0, -5, 1), the per-entry one has 8 states.
TEST(TfMatrix, CompactRealizationOfNoguchi443IsMinimal) {
  TfMatrix P(2, 2);
  const Polynomial d1({1, 5, 0}), d2({1, -1, 0});
  P(0, 0) = TransferFunction(Polynomial({4}), d1);
  P(0, 1) = TransferFunction(Polynomial({1}), d1);
  P(1, 0) = TransferFunction(Polynomial({2}), d2);
  P(1, 1) = TransferFunction(Polynomial({3}), d2);
  const StateSpace c = P.realizeCompact();
  EXPECT_EQ(P.realize().numStates(), 8);
  EXPECT_EQ(P.realizeByColumn().numStates(), 8);
  EXPECT_EQ(P.realizeByRow().numStates(), 4);
  EXPECT_EQ(c.numStates(), 4);
  for (const std::complex<double> s : {std::complex<double>(0.0, 0.5), {0.7, 1.3}, {-2.0, 9.0}})
    EXPECT_LT((responseOf(c, s) - P(s)).norm(), 1e-10 * (1.0 + P(s).norm()));
  // SISO keeps the controllable canonical form (the tie goes to realize()).
  const TfMatrix g(TransferFunction(Polynomial({1, 2}), Polynomial({1, 3, 5})));
  EXPECT_TRUE(g.realizeCompact().A.isApprox(g.realize().A));
  EXPECT_TRUE(g.realizeCompact().C.isApprox(g.realize().C));
}

TEST(Zoh, DoubleIntegratorIsExact) {
  // Rigid body 1/(m s^2) of textbook Sec. 2.2.1 with the exact ZOH (5.13) of Sec. 5.1.1:
  // Ad = [[1, Ts], [0, 1]], Bd = [Ts^2/(2m); Ts/m].
  const double m = 2.0, Ts = 0.01;
  StateSpace ss{(Mat(2, 2) << 0, 1, 0, 0).finished(), (Mat(2, 1) << 0, 1 / m).finished(),
                (Mat(1, 2) << 1, 0).finished(), Mat::Zero(1, 1)};
  const DiscreteStateSpace d = discretizeZoh(ss, Ts);
  EXPECT_NEAR(d.Ad(0, 1), Ts, 1e-15);
  EXPECT_NEAR(d.Bd(0, 0), Ts * Ts / (2 * m), 1e-15);
  EXPECT_NEAR(d.Bd(1, 0), Ts / m, 1e-15);
  EXPECT_THROW(discretizeZoh(ss, 0.0), Error);
  EXPECT_THROW(discretizeZoh(ss, -1.0), Error);
}

TEST(Zoh, RcStepMatchesClosedForm) {
  // v_c[k] = E (1 - e^{-k Ts/(RC)}) exactly at the sampling instants.
  const double RC = 0.05, E = 3.0, Ts = 1e-3;
  LtiBlock b(TransferFunction(Polynomial({1}), Polynomial({RC, 1})), Ts);
  Vec u = Vec::Constant(1, E);
  for (int k = 0; k < 200; ++k) {
    EXPECT_NEAR(b.output(u)(0), E * (1 - std::exp(-k * Ts / RC)), 1e-12) << "k=" << k;
    b.step(u);
  }
}

TEST(Zoh, ExpmOfLargeNormMatrix) {
  Mat A(2, 2);
  A << -50, 20, 0, -30;
  const Mat E = expm(A);
  EXPECT_NEAR(E(0, 0), std::exp(-50.0), 1e-25);
  EXPECT_NEAR(E(1, 1), std::exp(-30.0), 1e-18);
  EXPECT_NEAR(E(0, 1), 20 * (std::exp(-30.0) - std::exp(-50.0)) / 20.0, 1e-18);
}

TEST(LtiPlant, ZohAndRk4Agree) {
  // Second-order step: 1/(s^2+7s+12), y(t) = 1/12 - e^{-3t}/3 + e^{-4t}/4.
  const TransferFunction g(Polynomial({1}), Polynomial({1, 7, 12}));
  LtiPlant::Params p;
  p.ss = g.realize();
  LtiPlant zoh(p);
  p.integrator = Integrator::kRk4;
  p.substeps = 2;
  LtiPlant rk4(p);
  const Vec u = Vec::Ones(1);
  const double Ts = 1e-3;
  for (int k = 1; k <= 2000; ++k) {
    zoh.step(u, Ts);
    rk4.step(u, Ts);
    const double t = k * Ts;
    const double exact = 1.0 / 12 - std::exp(-3 * t) / 3 + std::exp(-4 * t) / 4;
    ASSERT_NEAR(zoh.output()(0), exact, 1e-12);
    ASSERT_NEAR(rk4.output()(0), exact, 1e-11);
  }
  EXPECT_THROW(zoh.step(Vec::Ones(2), Ts), Error);
  p.ss.D = Mat::Ones(1, 1);
  EXPECT_THROW(LtiPlant{p}, Error);
}
