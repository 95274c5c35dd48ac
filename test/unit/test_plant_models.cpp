// SPDX-License-Identifier: BSD-3-Clause
// Unit tests of the physical plants: model car (Noguchi §3.4.1, eqs. (38)-(45)), coupled carts
// (Noguchi §3.4.3, eqs. (47)-(51)), two-inertia system (control textbook Sec. 2.2.1), 2-link
// manipulator (control textbook Sec. 6.4.1).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "feedback_error_learning/core/lti/state_space.hpp"
#include "feedback_error_learning/core/plants/coupled_carts.hpp"
#include "feedback_error_learning/core/plants/model_car.hpp"
#include "feedback_error_learning/core/plants/plant.hpp"
#include "feedback_error_learning/core/plants/two_inertia.hpp"
#include "feedback_error_learning/core/plants/two_link.hpp"


using namespace fel;
using cd = std::complex<double>;

namespace {

Eigen::MatrixXcd transferMatrix(const StateSpace& ss, cd s) {
  const int n = ss.numStates();
  return ss.C.cast<cd>() * (s * Eigen::MatrixXcd::Identity(n, n) - ss.A.cast<cd>()).inverse() * ss.B.cast<cd>();
}

Vec scalar(double v) { return Vec::Constant(1, v); }

}  // namespace

// Noguchi §3.4.1, eq. (45): the linearised car is 9/s^2 -- a constant steering u = c gives
// x1(t) = 9 c t^2 / 2 (the rigid-body oracle x = t^2 F/(2m) of textbook eq. (2.35)), x2 = v t.
TEST(ModelCar_Noguchi_3_4_1, LinearIsNineOverSSquared) {
  ModelCarPlant::Params p;
  p.linear = true;
  ModelCarPlant car(p);
  const double c = 0.02, Ts = 1e-3;
  for (int k = 1; k <= 3000; ++k) {
    car.step(scalar(c), Ts);
    const double t = k * Ts;
    ASSERT_NEAR(car.output()(0), 9.0 * c * t * t / 2.0, 1e-12) << "t=" << t;
    ASSERT_NEAR(car.state()(2), 1.5 * t, 1e-12);
    ASSERT_NEAR(car.outputRate()(0), 9.0 * c * t, 1e-12);
  }
}

// Noguchi §3.4.1: (38)-(40) and (41)-(42) agree for small angles; the difference is third order
// in the angle amplitude, so it also shows up (and the test can fail) for large angles.
TEST(ModelCar_Noguchi_3_4_1, LinearAndNonlinearAgreeForSmallAngles) {
  auto run = [](double eps, bool linear) {
    ModelCarPlant::Params p;
    p.linear = linear;
    p.substeps = 2;
    ModelCarPlant car(p);
    const double Ts = 1e-3;
    // A zero-mean steering input keeps the heading small: x0 = (v/l) eps (1 - cos t).
    for (int k = 0; k < 5000; ++k) car.step(scalar(eps * std::sin(k * Ts)), Ts);
    return car.state();
  };
  const Vec lin_small = run(0.005, true), nl_small = run(0.005, false);
  const double rel_small = std::abs(lin_small(1) - nl_small(1)) / std::abs(lin_small(1));
  EXPECT_LT(rel_small, 1e-3);
  EXPECT_NEAR(nl_small(2), 1.5 * 5.0, 1.5 * 5.0 * 1e-3);  // x2 ~ v t for small headings
  const Vec lin_big = run(0.1, true), nl_big = run(0.1, false);
  const double rel_big = std::abs(lin_big(1) - nl_big(1)) / std::abs(lin_big(1));
  EXPECT_GT(rel_big, 10.0 * rel_small);  // cubic growth of the mismatch: (0.1/0.005)^2 = 400
  EXPECT_GT(rel_big, 0.01);
}

TEST(ModelCar_Noguchi_3_4_1, RunTimeParametersAndPreconditions) {
  ModelCarPlant car(ModelCarPlant::Params{});
  EXPECT_DOUBLE_EQ(car.parameter("v"), 1.5);
  EXPECT_DOUBLE_EQ(car.parameter("l"), 0.25);
  car.setParameter("v", 3.0);  // gain v^2/l = 36
  ModelCarPlant::Params lp;
  lp.linear = true;
  ModelCarPlant lin(lp);
  lin.setParameter("v", 3.0);
  for (int k = 0; k < 1000; ++k) lin.step(scalar(0.01), 1e-3);
  EXPECT_NEAR(lin.output()(0), 36.0 * 0.01 / 2.0, 1e-12);
  try {
    car.setParameter("l", -1.0);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("plant.l"), std::string::npos) << e.what();
  }
  EXPECT_DOUBLE_EQ(car.parameter("l"), 0.25);  // unchanged after the failed set
  EXPECT_THROW(car.setParameter("v", 0.0), Error);
  EXPECT_THROW(car.setParameter("v", NAN), Error);
  EXPECT_THROW(car.setParameter("mass", 1.0), Error);
  EXPECT_THROW(car.parameter("mass"), Error);
  ModelCarPlant::Params bad;
  bad.x0 = Vec::Zero(2);
  EXPECT_THROW(ModelCarPlant{bad}, Error);
  bad = ModelCarPlant::Params{};
  bad.substeps = 0;
  EXPECT_THROW(ModelCarPlant{bad}, Error);
  EXPECT_THROW(car.step(Vec::Zero(2), 1e-3), Error);
  EXPECT_THROW(car.step(scalar(0.0), 0.0), Error);
}

// Noguchi §3.4.3, eq. (51): the realization (49)-(50) with m1 = 0.5, m2 = 0.3, k = 0.5, d = 0.1
// has the transfer matrix 10/(s^2 (15 s^2 + 8 s + 40)) [[3s^2+s+5, s+5], [s+5, 5s^2+s+5]] (the
// exact form, our arithmetic) and, to the printed precision, the coefficients of (51).
TEST(CoupledCarts_Noguchi_3_4_3, TransferMatrixEqualsSpec51) {
  const StateSpace ss = CoupledCartsPlant::modelOf(CoupledCartsPlant::Params{});
  for (cd s : {cd(0.3, 1.0), cd(2.0, -0.5), cd(-1.0, 2.0), cd(0.05, 0.0)}) {
    const Eigen::MatrixXcd G = transferMatrix(ss, s);
    const cd f = 10.0 / (s * s * (15.0 * s * s + 8.0 * s + 40.0));
    Eigen::MatrixXcd exact(2, 2);
    exact << f * (3.0 * s * s + s + 5.0), f * (s + 5.0), f * (s + 5.0), f * (5.0 * s * s + s + 5.0);
    EXPECT_LT((G - exact).norm(), 1e-12 * exact.norm()) << "s=" << s;
    // (51) as printed: 1/d(s) [[2s^2 + 0.6667s + 3.333, 0.6667s + 3.333], [.., 3.333s^2 + ..]].
    const cd d = s * s * s * s + 0.5333 * s * s * s + 2.667 * s * s;
    Eigen::MatrixXcd printed(2, 2);
    printed << (2.0 * s * s + 0.6667 * s + 3.333) / d, (0.6667 * s + 3.333) / d,
        (0.6667 * s + 3.333) / d, (3.333 * s * s + 0.6667 * s + 3.333) / d;
    EXPECT_LT((G - printed).norm(), 2e-3 * exact.norm()) << "s=" << s;
  }
  // Poles [-0.2667 +/- 1.6111i, 0, 0] and Lambda = C A B = diag(2, 10/3).
  const Eigen::VectorXcd poles = ss.poles();
  int zero = 0, osc = 0;
  for (int i = 0; i < poles.size(); ++i) {
    zero += std::abs(poles(i)) < 1e-6;
    osc += std::abs(poles(i) - cd(-0.26667, 1.61107)) < 1e-4 || std::abs(poles(i) - cd(-0.26667, -1.61107)) < 1e-4;
  }
  EXPECT_EQ(zero, 2);
  EXPECT_EQ(osc, 2);
  const Mat lambda = ss.C * ss.A * ss.B;
  EXPECT_NEAR(lambda(0, 0), 2.0, 1e-12);
  EXPECT_NEAR(lambda(1, 1), 10.0 / 3.0, 1e-12);
  EXPECT_NEAR(lambda(0, 1), 0.0, 1e-12);
  EXPECT_LT((ss.C * ss.B).norm(), 1e-15);  // relative degree 2 in both rows
}

TEST(CoupledCarts_Noguchi_3_4_3, ZohAndRk4AgreeAndParametersChange) {
  CoupledCartsPlant::Params p;
  CoupledCartsPlant zoh(p);
  p.integrator = Integrator::kRk4;
  p.substeps = 2;
  CoupledCartsPlant rk4(p);
  Vec u(2);
  for (int k = 0; k < 3000; ++k) {
    u << std::sin(0.003 * k), 0.5 * std::cos(0.002 * k);
    zoh.step(u, 1e-3);
    rk4.step(u, 1e-3);
  }
  EXPECT_LT((zoh.state() - rk4.state()).norm(), 1e-10 * zoh.state().norm());
  EXPECT_NEAR(zoh.outputRate()(0), zoh.state()(1), 0.0);
  EXPECT_NEAR(zoh.outputRate()(1), zoh.state()(3), 0.0);
  zoh.setParameter("m1", 1.0);
  EXPECT_NEAR(zoh.model().B(1, 0), 1.0, 1e-15);
  EXPECT_THROW(zoh.setParameter("m1", 0.0), Error);
  EXPECT_THROW(zoh.setParameter("k", -1.0), Error);
  EXPECT_THROW(zoh.setParameter("mass", 1.0), Error);
  EXPECT_DOUBLE_EQ(zoh.parameter("m1"), 1.0);
  EXPECT_DOUBLE_EQ(zoh.parameter("d"), 0.1);
}

// Textbook Sec. 2.2.1, (2.53)-(2.54) as we corrected them (the printed numerators are garbled):
// x1/F = (m2 s^2 + d s + k)/(s^2 [m1 m2 s^2 + (m1+m2) d s + (m1+m2) k]) and
// x2/F = (d s + k)/(same).
TEST(TwoInertia_Textbook_1_3, TransferFunctionsMatchCorrectedForm) {
  TwoInertiaPlant::Params p;
  p.m1 = 1.3;
  p.m2 = 0.7;
  p.k = 50.0;
  p.d = 0.4;
  const StateSpace motor = TwoInertiaPlant::modelOf(p);
  p.load_side = true;
  const StateSpace load = TwoInertiaPlant::modelOf(p);
  for (cd s : {cd(0.2, 3.0), cd(-0.5, 7.0), cd(1.0, 0.1)}) {
    const cd den = s * s * (p.m1 * p.m2 * s * s + (p.m1 + p.m2) * p.d * s + (p.m1 + p.m2) * p.k);
    EXPECT_LT(std::abs(transferMatrix(motor, s)(0, 0) - (p.m2 * s * s + p.d * s + p.k) / den), 1e-12);
    EXPECT_LT(std::abs(transferMatrix(load, s)(0, 0) - (p.d * s + p.k) / den), 1e-12);
  }
  // Defaults: anti-resonance sqrt(k/m2) = 20 rad/s and resonance sqrt(k (m1+m2)/(m1 m2)) for d -> 0.
  TwoInertiaPlant::Params q;
  q.d = 0.0;
  const Eigen::VectorXcd poles = TwoInertiaPlant::modelOf(q).poles();
  double wmax = 0.0;
  for (int i = 0; i < poles.size(); ++i) wmax = std::max(wmax, std::abs(poles(i).imag()));
  EXPECT_NEAR(wmax, std::sqrt(200.0 * 1.5 / 0.5), 1e-9);
  TwoInertiaPlant plant(TwoInertiaPlant::Params{});
  EXPECT_THROW(plant.setParameter("k", 0.0), Error);
  EXPECT_THROW(plant.setParameter("J", 1.0), Error);
  plant.setParameter("m2", 2.0);
  EXPECT_DOUBLE_EQ(plant.parameter("m2"), 2.0);
}

// Textbook Sec. 6.4.1: with tau = 0 the kinetic energy (1/2) q'^T M(q) q' is conserved (no
// potential in the horizontal plane); with a torque, dU/dt = q'^T tau.
TEST(TwoLink_Textbook_1_6, EnergyIsConservedAndWorkBalances) {
  TwoLinkPlant::Params p;
  p.x0 = (Vec(4) << 0.1, 1.2, 2.0, -3.0).finished();
  TwoLinkPlant arm(p);
  const double U0 = arm.kineticEnergy(arm.state());
  const double Ts = 1e-3;
  for (int k = 0; k < 2000; ++k) arm.step(Vec::Zero(2), Ts);
  EXPECT_NEAR(arm.kineticEnergy(arm.state()), U0, 1e-9 * U0);
  // The coupling is real: q2 - q1 changed, so the trajectory is not a trivial rotation.
  EXPECT_GT(std::abs((arm.state()(1) - arm.state()(0)) - 1.1), 0.1);

  TwoLinkPlant pushed(p);
  Vec tau(2);
  tau << 0.05, -0.02;
  double work = 0.0;
  const double h = 1e-4;
  for (int k = 0; k < 20000; ++k) {
    const Vec qd0 = pushed.state().tail(2);
    pushed.step(tau, h);
    const Vec qd1 = pushed.state().tail(2);
    work += 0.5 * h * (qd0 + qd1).dot(tau);  // trapezoid of q'^T tau
  }
  EXPECT_NEAR(pushed.kineticEnergy(pushed.state()) - U0, work, 1e-6 * std::abs(work) + 1e-9);
}

// Textbook Sec. 6.4.1: M q'' + c(q, q') = tau, checked at q2 - q1 = pi/2 (cos = 0: M diagonal)
// and against a finite difference of the simulated velocity at a generic state.
TEST(TwoLink_Textbook_1_6, EquationsOfMotion) {
  TwoLinkPlant::Params p;
  p.x0 = (Vec(4) << 0.0, M_PI / 2, 0.0, 0.0).finished();
  TwoLinkPlant arm(p);
  const Mat M = arm.inertia(p.x0.head(2));
  EXPECT_NEAR(M(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(M(0, 0), p.J_m1 + (p.m1 + p.m2) * p.l * p.l, 1e-15);
  Vec tau(2);
  tau << 0.3, 0.1;
  const double h = 1e-6;
  arm.step(tau, h);
  EXPECT_NEAR(arm.state()(2) / h, tau(0) / M(0, 0), 1e-4 * tau(0) / M(0, 0));

  p.x0 = (Vec(4) << 0.4, 1.3, 1.5, -0.7).finished();
  TwoLinkPlant g(p);
  const Vec q = p.x0.head(2), qd = p.x0.tail(2);
  const Vec qdd = g.inertia(q).inverse() * (tau - g.coriolis(q, qd));
  g.step(tau, h);
  const Vec fd = (g.state().tail(2) - qd) / h;
  EXPECT_LT((fd - qdd).norm(), 1e-4 * qdd.norm());
  // c = [-m2 l^2 sin(q2-q1) q2'^2; m2 l^2 sin(q2-q1) q1'^2].
  const double k = p.m2 * p.l * p.l * std::sin(q(1) - q(0));
  EXPECT_NEAR(g.coriolis(q, qd)(0), -k * qd(1) * qd(1), 1e-15);
  EXPECT_NEAR(g.coriolis(q, qd)(1), k * qd(0) * qd(0), 1e-15);
  EXPECT_EQ(g.outputRate().size(), 2);
}

TEST(TwoLink_Textbook_1_6, Preconditions) {
  TwoLinkPlant::Params p;
  p.J_m1 = 0.0;
  p.m1 = 0.0;  // M singular at q2 - q1 = 0
  EXPECT_THROW(TwoLinkPlant{p}, Error);
  TwoLinkPlant arm(TwoLinkPlant::Params{});
  EXPECT_THROW(arm.setParameter("l", 0.0), Error);
  EXPECT_THROW(arm.setParameter("J_m3", 0.1), Error);
  arm.setParameter("m2", 2.0);
  EXPECT_DOUBLE_EQ(arm.parameter("m2"), 2.0);
  EXPECT_THROW(arm.step(Vec::Zero(1), 1e-3), Error);
}

// An additive input disturbance acts like an input: the rigid body 1/(m s^2) (here the
// two-inertia system with a stiff coupling is not needed: the carts with k = d = 0 and u = 0)
// with a constant force F on cart 1 gives y1 = F t^2/(2 m1) (textbook Sec. 2.2.1, (2.35)).
TEST(PlantDisturbance, ConstantForceOnRigidBody) {
  CoupledCartsPlant::Params p;
  p.k = 0.0;
  p.d = 0.0;
  for (Integrator integ : {Integrator::kZoh, Integrator::kRk4}) {
    p.integrator = integ;
    CoupledCartsPlant carts(p);
    carts.setInputDisturbance([](double) { return (Vec(2) << 0.7, 0.0).finished(); });
    EXPECT_TRUE(carts.hasInputDisturbance());
    for (int k = 1; k <= 1000; ++k) {
      carts.step(Vec::Zero(2), 1e-3);
      const double t = k * 1e-3;
      ASSERT_NEAR(carts.output()(0), 0.7 * t * t / (2 * 0.5), 1e-12);
      ASSERT_NEAR(carts.output()(1), 0.0, 1e-15);
    }
  }
}

// The plant clock equals the engine's t_k = k Ts exactly (no drift by repeated addition), also
// after a reset and after a change of Ts.
TEST(PlantClock, TimeIsExactlyKTs) {
  CoupledCartsPlant carts(CoupledCartsPlant::Params{});
  ModelCarPlant car(ModelCarPlant::Params{});
  for (int rep = 0; rep < 2; ++rep) {
    for (int k = 1; k <= 100000; ++k) {
      carts.step(Vec::Zero(2), 1e-3);
      car.step(Vec::Zero(1), 1e-3);
      ASSERT_EQ(carts.time(), k * 1e-3) << "k=" << k;
      ASSERT_EQ(car.time(), k * 1e-3) << "k=" << k;
    }
    carts.reset();
    car.reset();
    EXPECT_EQ(car.time(), 0.0);
  }
  for (int k = 0; k < 10; ++k) car.step(Vec::Zero(1), 1e-3);
  for (int k = 1; k <= 10; ++k) {
    car.step(Vec::Zero(1), 1e-4);
    EXPECT_NEAR(car.time(), 0.01 + k * 1e-4, 1e-15);
  }
}

// Run-time parameters m1, m2, k, d of the coupled carts (Noguchi §3.4.3) and the two-inertia
// system (textbook Sec. 2.2.1): set, read back, change the model, reject bad names and values
// without changing anything.
TEST(PlantParameters, MassSpringPairParametersOfCartsAndTwoInertia) {
  CoupledCartsPlant carts(CoupledCartsPlant::Params{});
  TwoInertiaPlant two(TwoInertiaPlant::Params{});
  for (Plant* p : {static_cast<Plant*>(&carts), static_cast<Plant*>(&two)}) {
    for (const char* name : {"m1", "m2", "k", "d"}) {
      const double before = p->parameter(name);
      p->setParameter(name, before * 2.0 + 0.1);
      EXPECT_DOUBLE_EQ(p->parameter(name), before * 2.0 + 0.1) << p->type() << "." << name;
    }
    EXPECT_THROW(p->setParameter("mass", 1.0), Error) << p->type();
    EXPECT_THROW(p->parameter("mass"), Error) << p->type();
    const double m1 = p->parameter("m1");
    EXPECT_THROW(p->setParameter("m1", -1.0), Error) << p->type();
    EXPECT_DOUBLE_EQ(p->parameter("m1"), m1) << p->type() << ": a refused value changed the plant";
  }
  // The model follows the parameter: doubling k on the carts changes the state matrix.
  CoupledCartsPlant a(CoupledCartsPlant::Params{});
  CoupledCartsPlant b(CoupledCartsPlant::Params{});
  b.setParameter("k", 2.0 * b.parameter("k"));
  const Vec u = Vec::Ones(2);
  for (int i = 0; i < 100; ++i) { a.step(u, 1e-3); b.step(u, 1e-3); }
  EXPECT_GT((a.state() - b.state()).norm(), 1e-9);
}
