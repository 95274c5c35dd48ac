// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/studies/study_summary.hpp"

#include <algorithm>
#include <functional>
#include <map>

namespace fel {
namespace study {

std::vector<double> quantileEdges(std::vector<double> values, int bins) {
  require(bins >= 1, "quantileEdges: bins must be >= 1");
  std::sort(values.begin(), values.end());
  std::vector<double> edges;
  const size_t n = values.size();
  for (int q = 1; q < bins && n > 0; ++q) {
    const double e = values[static_cast<size_t>(q) * n / static_cast<size_t>(bins)];
    if (e > values.front() && (edges.empty() || e > edges.back())) edges.push_back(e);
  }
  return edges;
}

size_t binOf(const std::vector<double>& edges, double v) {
  return static_cast<size_t>(std::upper_bound(edges.begin(), edges.end(), v) - edges.begin());
}

namespace {

using Feature = std::function<double(const search::PlantFeatures&)>;

}  // namespace

StudySummary summarize(const std::vector<Outcome>& rows, int bins) {
  require(bins >= 1, "summarize: bins must be >= 1");
  StudySummary s;
  std::map<std::string, size_t> method_index;
  for (const auto& r : rows)
    if (method_index.emplace(r.method, s.methods.size()).second) s.methods.push_back(r.method);
  const size_t m = s.methods.size();
  // outcome[method][plant]: every method must have run every plant of the first, once.
  std::vector<std::map<int, const Outcome*>> by_plant(m);
  for (const auto& r : rows) {
    auto& mp = by_plant[method_index[r.method]];
    require(mp.emplace(r.plant, &r).second,
            "study: plant No. " + std::to_string(r.plant) + " appears twice for " + r.method);
    if (r.method == s.methods.front()) s.plants.push_back(r.plant);
  }
  for (size_t k = 1; k < m; ++k) {
    bool same = by_plant[k].size() == by_plant[0].size();
    for (const auto& kv : by_plant[0]) same = same && by_plant[k].count(kv.first);
    require(same, "study: " + s.methods[k] + " was not run on the same plants as " + s.methods[0]);
  }

  for (size_t k = 0; k < m; ++k) {
    MethodSummary ms;
    ms.method = s.methods[k];
    for (int p : s.plants) {
      const Outcome& o = *by_plant[k][p];
      ++ms.runs;
      switch (o.cause) {
        case search::FailureCause::kNone: ++ms.successes; break;
        case search::FailureCause::kDiverged: ++ms.diverged; break;
        case search::FailureCause::kBlewUp: ++ms.blew_up; break;
        case search::FailureCause::kNotConverged: ++ms.not_converged; break;
      }
      if (o.cause != search::FailureCause::kNone) ms.failed.push_back(p);
      if (o.cause == search::FailureCause::kDiverged) ms.diverged_plants.push_back(p);
    }
    ms.wilson = stats::wilson(ms.successes, ms.runs);
    s.per_method.push_back(ms);
  }

  for (size_t a = 0; a < m; ++a)
    for (size_t b = a + 1; b < m; ++b) {
      PairedComparison pc;
      pc.a = s.methods[a];
      pc.b = s.methods[b];
      for (int p : s.plants) {
        const bool sa = by_plant[a][p]->cause == search::FailureCause::kNone;
        const bool sb = by_plant[b][p]->cause == search::FailureCause::kNone;
        (sa ? (sb ? pc.both : pc.only_a) : (sb ? pc.only_b : pc.neither))++;
      }
      pc.test = stats::mcnemar(pc.only_a, pc.only_b);
      s.pairs.push_back(pc);
    }

  if (m == 0) return s;
  auto failures = [&](int p, std::vector<long>& f) {
    for (size_t k = 0; k < m; ++k) f[k] += by_plant[k][p]->cause != search::FailureCause::kNone;
  };
  // Categorical: the pole classes, in their fixed order, empty classes left out.
  FeatureTable poles;
  poles.feature = "poles";
  poles.categorical = true;
  for (search::PoleClass c : {search::PoleClass::kStableReal, search::PoleClass::kStableComplex,
                              search::PoleClass::kUnstableReal, search::PoleClass::kUnstableComplex}) {
    FeatureBin bin;
    bin.label = search::poleClassName(c);
    bin.failures.assign(m, 0);
    for (int p : s.plants)
      if (by_plant[0][p]->features.poles == c) {
        ++bin.plants;
        failures(p, bin.failures);
      }
    if (bin.plants > 0) poles.bins.push_back(bin);
  }
  s.features.push_back(poles);
  // Continuous: quantile bins over the study's plants.
  const std::pair<const char*, Feature> continuous[] = {
      {"zero", [](const search::PlantFeatures& f) { return f.zero; }},
      {"b1_over_a2", [](const search::PlantFeatures& f) { return f.b1_over_a2; }},
      {"loop_pole", [](const search::PlantFeatures& f) { return f.loop_pole; }},
  };
  for (const auto& feat : continuous) {
    std::vector<double> v;
    for (int p : s.plants) v.push_back(feat.second(by_plant[0][p]->features));
    const std::vector<double> edges = quantileEdges(v, bins);
    FeatureTable t;
    t.feature = feat.first;
    t.bins.resize(edges.size() + 1);
    const double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
    for (size_t i = 0; i < t.bins.size(); ++i) {
      t.bins[i].lo = i == 0 ? lo : edges[i - 1];
      t.bins[i].hi = i == edges.size() ? hi : edges[i];
      t.bins[i].failures.assign(m, 0);
    }
    for (size_t i = 0; i < s.plants.size(); ++i) {
      FeatureBin& b = t.bins[binOf(edges, v[i])];
      ++b.plants;
      failures(s.plants[i], b.failures);
    }
    s.features.push_back(t);
  }
  return s;
}

}  // namespace study
}  // namespace fel
