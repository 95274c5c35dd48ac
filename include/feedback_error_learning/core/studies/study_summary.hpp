// SPDX-License-Identifier: BSD-3-Clause
/// @file study_summary.hpp
/// What a random-search study says, computed from its per-run outcomes: per method the success
/// rate with its 95 % Wilson interval and the failure causes; per pair of methods on the same
/// plants McNemar's paired comparison; and where the failures lie over the plant features
/// (the classes of the open-loop poles, and quantile bins of the zero, of b1/a2 and of the
/// fastest loop pole).
#pragma once

#include <string>
#include <vector>

#include "feedback_error_learning/core/studies/plant_features.hpp"
#include "feedback_error_learning/core/studies/statistics.hpp"

namespace fel {
namespace study {

/// One run of a study: one method on one plant.
struct Outcome {
  std::string method;
  int plant = 0;  ///< plant No.
  search::FailureCause cause = search::FailureCause::kNone;  ///< kNone: it succeeded
  search::PlantFeatures features;
};

struct MethodSummary {
  std::string method;
  long runs = 0, successes = 0;
  stats::Interval wilson;  ///< 95 % Wilson interval of successes / runs
  long diverged = 0, blew_up = 0, not_converged = 0;
  std::vector<int> failed, diverged_plants;  ///< plant numbers, in row order
};

/// Two methods on the same plants (a before b in the study's method order).
struct PairedComparison {
  std::string a, b;
  long both = 0, only_a = 0, only_b = 0, neither = 0;  ///< plants by who succeeds
  stats::McNemar test;  ///< on (only_a, only_b)
};

/// One class or quantile bin of a feature: its plants and, per method, their failures.
struct FeatureBin {
  std::string label;  ///< class name (categorical features), empty for a bin
  double lo = 0.0, hi = 0.0;  ///< bin [lo, hi), the last one [lo, hi]
  long plants = 0;
  std::vector<long> failures;  ///< per method, in the study's method order
};

struct FeatureTable {
  std::string feature;  ///< "poles", "zero", "b1_over_a2", "loop_pole" (the CSV's columns)
  bool categorical = false;
  std::vector<FeatureBin> bins;
};

struct StudySummary {
  std::vector<std::string> methods;  ///< in order of first appearance
  std::vector<int> plants;           ///< plant numbers, in the first method's row order
  std::vector<MethodSummary> per_method;
  std::vector<PairedComparison> pairs;  ///< every pair i < j of methods
  std::vector<FeatureTable> features;
};

/// Quantile bin edges of `values` into `bins` bins: the values at the ranks floor(q n / bins),
/// q = 1 .. bins - 1, of the sorted values, without repeats or the minimum (so every bin
/// [e_{i-1}, e_i) holds at least one value). @throws Error if bins < 1.
std::vector<double> quantileEdges(std::vector<double> values, int bins);
/// The bin of v among `edges`: the number of edges <= v.
size_t binOf(const std::vector<double>& edges, double v);

/// @param bins quantile bins of each continuous feature (5: quintiles).
/// @throws Error if the methods were not run on the same plants (each plant once per method)
/// or bins < 1.
StudySummary summarize(const std::vector<Outcome>& rows, int bins = 5);

}  // namespace study
}  // namespace fel
