// SPDX-License-Identifier: BSD-3-Clause
// Noguchi 2011 true parameter values (printed in eqs. (37), (92), (94); the others follow from
// the parameterisations of Ch. 3-5) and the transfer-function identity check, computed from the
// experiment files themselves; parameter counts (Secs. 3.3, 3.4.2, 3.4.4, 5.5, 5.6).
#include <gtest/gtest.h>

#include "feedback_error_learning/config/true_values.hpp"

using namespace fel;

namespace {

config::Experiment loadFile(const std::string& name) {
  const std::string path = std::string(FEL_SOURCE_DIR) + "/config/experiments/" + name;
  return config::loadExperiment(config::loadYamlFile(path), name);
}

config::TrueValueReport report(const std::string& file, const std::string& law) {
  const auto ex = loadFile(file);
  const auto r = config::trueValuesFor(ex, law);
  EXPECT_EQ(r.size(), 1u);
  return r.at(0);
}

void expectRow(const Mat& th, int row, const std::vector<double>& v, double tol = 1e-6) {
  ASSERT_EQ(th.cols(), static_cast<int>(v.size()));
  for (size_t j = 0; j < v.size(); ++j)
    EXPECT_NEAR(th(row, static_cast<int>(j)), v[j], tol * std::max(1.0, std::abs(v[j]))) << "column " << j;
}

}  // namespace

// Sec. 3.3, eq. (37): H_0 = 1, J_0 = (8, 3); conventional [7,9] c = [-8, -13], d = [16, 16], k = 1.
TEST(NoguchiTrueValues, Sec3_3_Eq37) {
  const auto p = report("noguchi_3_3_alpha0p5.yaml", "pit_fel");
  EXPECT_EQ(p.num_parameters, 3);
  EXPECT_EQ(p.values.nullity, 0);
  expectRow(p.values.theta, 0, {1, 8, 3});
  EXPECT_LT(p.identity_error, 1e-9);
  const auto g = report("noguchi_3_3_alpha0p5.yaml", "fel_gradient");
  EXPECT_EQ(g.num_parameters, 5);
  expectRow(g.values.theta, 0, {-8, -13, 16, 16, 1});
  EXPECT_LT(g.identity_error, 1e-9);
}

// Sec. 4.4.1, eq. (92): F_0 = [32 12], H_0 = 4 (Appendix D with the 1/c_j scaling caveat);
// Muramatsu c = [-52, -12], d = [21, 6], k = 4.
TEST(NoguchiTrueValues, Sec4_4_1_Eq92) {
  const auto p = report("noguchi_4_4_1.yaml", "pit_fel_improved");
  expectRow(p.values.theta, 0, {32, 12, 4});
  EXPECT_LT(p.identity_error, 1e-9);
  const auto m = report("noguchi_4_4_1.yaml", "fel_muramatsu");
  expectRow(m.values.theta, 0, {-52, -12, 21, 6, 4});
  EXPECT_LT(m.identity_error, 1e-9);
}

// Sec. 4.4.2, eq. (94): F_0 = [[-12, -20.25], [4, -11.25]], H_0 = [[4, 4.5], [0, 4.5]];
// Alali C = [[-29/4, -99/8], [53/12, -39/8]], D = [[-19/16, -9/16], [-5/48, -21/16]].
TEST(NoguchiTrueValues, Sec4_4_2_Eq94) {
  const auto p = report("noguchi_4_4_2.yaml", "pit_fel_improved");
  expectRow(p.values.theta, 0, {-12, -20.25, 4, 4.5});
  expectRow(p.values.theta, 1, {4, -11.25, 0, 4.5});
  const auto g = report("noguchi_4_4_2.yaml", "fel_gradient");
  expectRow(g.values.theta, 0, {-29.0 / 4, -99.0 / 8, -19.0 / 16, -9.0 / 16, 4, 4.5});
  expectRow(g.values.theta, 1, {53.0 / 12, -39.0 / 8, -5.0 / 48, -21.0 / 16, 0, 4.5});
  EXPECT_LT(g.identity_error, 1e-9);
}

// Sec. 4.4.3 (not printed in the thesis; our values from the Ch. 4 parameterisation).
TEST(NoguchiTrueValues, Sec4_4_3) {
  const auto p = report("noguchi_4_4_3.yaml", "pit_fel_improved");
  expectRow(p.values.theta, 0, {-76.8, -14.4, 41.00625, 20.25, 4.8, -2.025});
  expectRow(p.values.theta, 1, {51.2, 9.6, -164.025, -81.0, -3.2, 8.1});
  EXPECT_LT(p.identity_error, 1e-9);
}

// Model car (Secs. 3.4.2, 4.5.1): F_0 = J_0 = [-625/9, -250/9], H_0 = 25/9; 5 -> 3 parameters.
TEST(NoguchiTrueValues, ModelCar) {
  const auto p = report("noguchi_3_4_2_car.yaml", "pit_fel");
  EXPECT_EQ(p.num_parameters, 3);
  expectRow(p.values.theta, 0, {25.0 / 9, -625.0 / 9, -250.0 / 9});
  const auto g = report("noguchi_3_4_2_car.yaml", "fel_gradient");
  EXPECT_EQ(g.num_parameters, 5);
  expectRow(g.values.theta, 0, {-625.0 / 9, -250.0 / 9, 0, 0, 25.0 / 9}, 1e-6);
  const auto i = report("noguchi_4_5_1_car.yaml", "pit_fel_improved");
  expectRow(i.values.theta, 0, {-625.0 / 9, -250.0 / 9, 25.0 / 9});
}

// Coupled carts (Secs. 3.4.4, 4.5.2): 20 -> 12 parameters; values not printed in the thesis,
// ours from the Ch. 3/4 parameterisation.
TEST(NoguchiTrueValues, CoupledCarts) {
  const auto p = report("noguchi_3_4_4_carts.yaml", "pit_fel");
  EXPECT_EQ(p.num_parameters, 12);
  expectRow(p.values.theta, 0, {8, 0, -120, -62.4, -10.125, -2.025});
  expectRow(p.values.theta, 1, {0, 6.075, -8, -1.6, -112.89375, -52.65});
  const auto g = report("noguchi_3_4_4_carts.yaml", "fel_gradient");
  EXPECT_EQ(g.num_parameters, 20);
  expectRow(g.values.theta, 0, {-191.9938, -78.4003, -8.0062, -2.0445, 9.00012, 2.00003, 0.012427, 0.0032152, 8, 0}, 1e-4);
  expectRow(g.values.theta, 1, {-10.0897, -1.4647, -141.7853, -58.7248, -0.070758, -0.016918, 4.74990, 0.999968, 0, 6.075}, 1e-4);
  EXPECT_LT(g.identity_error, 1e-9);
}

// Sec. 5.5.1: Ch. 4 F_0 = [7/8, -2425/4, -425/2], G_0 = 0.5, H_0 = 25; VFEL (7 parameters)
// F_0 = [-47/16, -5/4], G_0 = [5/4, 1], H_0 = 7/4, J_01 = 0, J_02 = 1.
TEST(NoguchiTrueValues, Sec5_5_1) {
  const auto p = report("noguchi_5_5_1.yaml", "pit_fel_improved");
  expectRow(p.values.theta, 0, {0.875, -606.25, -212.5, 0.5, 25});
  const auto v = report("noguchi_5_5_1.yaml", "vfel");
  EXPECT_EQ(v.num_parameters, 7);
  expectRow(v.values.theta, 0, {-47.0 / 16, -1.25, 1.25, 1, 1.75, 0, 1});
  EXPECT_LT(v.identity_error, 1e-9);
}

// Sec. 5.6.1: VFEL car, kappa = 5: F_0 = 20105/909, G_0 = 405/101, H_0 = -3841/909,
// J_01 = 950/909, J_02 = 10/909.
TEST(NoguchiTrueValues, Sec5_6_1_VfelCar) {
  const auto v = report("noguchi_5_6_1_car.yaml", "vfel");
  EXPECT_EQ(v.num_parameters, 5);
  expectRow(v.values.theta, 0, {20105.0 / 909, 405.0 / 101, -3841.0 / 909, 950.0 / 909, 10.0 / 909});
}

// Secs. 5.5.2 and 5.6.2: non-unique true values (the thesis does not discuss it: with MIMO and
// nu > 0 the identity does not fix every parameter of Lemma 5.1): the identity holds on a
// solution family; 16 and 28 parameters (Sec. 5.6.2 calls the 28 "very many").
TEST(NoguchiTrueValues, Sec5_5_2_And5_6_2_NonUnique) {
  const auto a = report("noguchi_5_5_2.yaml", "vfel");
  EXPECT_EQ(a.num_parameters, 16);
  EXPECT_GT(a.values.nullity, 0);
  EXPECT_LT(a.identity_error, 1e-9);
  const auto b = report("noguchi_5_6_2_carts.yaml", "vfel");
  EXPECT_EQ(b.num_parameters, 28);
  EXPECT_GT(b.values.nullity, 0);
  EXPECT_LT(b.identity_error, 1e-9);
}
