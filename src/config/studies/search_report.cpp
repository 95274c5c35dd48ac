// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/studies/search_report.hpp"

#include <cstdarg>
#include <cstdio>

#include "feedback_error_learning/core/studies/study_summary.hpp"

namespace fel {
namespace config {

namespace {

class Text {
 public:
  void operator()(const char* f, ...) __attribute__((format(printf, 2, 3))) {
    char buf[1024];
    va_list ap;
    va_start(ap, f);
    std::vsnprintf(buf, sizeof buf, f, ap);
    va_end(ap);
    s_ += buf;
  }
  const std::string& str() const { return s_; }

 private:
  std::string s_;
};

std::string numbers(const std::vector<int>& v, size_t max) {
  if (v.empty()) return "none";
  std::string s;
  for (size_t i = 0; i < v.size() && i < max; ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  if (v.size() > max) s += ", ... (" + std::to_string(v.size() - max) + " more; all in the CSV)";
  return s;
}

double pct(long k, long n) { return n > 0 ? 100.0 * static_cast<double>(k) / static_cast<double>(n) : 0.0; }

const char* featureTitle(const std::string& f) {
  if (f == "poles") return "open-loop poles";
  if (f == "zero") return "zero -b0/b1 [rad/s]";
  if (f == "b1_over_a2") return "high-frequency gain b1/a2";
  if (f == "loop_pole") return "fastest loop pole |s| [rad/s]";
  return f.c_str();
}

}  // namespace

std::string searchReport(const std::vector<SearchRun>& runs, const SearchReportContext& c) {
  std::vector<study::Outcome> outcomes;
  for (const auto& r : runs) outcomes.push_back({r.method, r.number, r.cause, r.features});
  const study::StudySummary s = study::summarize(outcomes, c.bins);
  const size_t m = s.methods.size();
  Text t;
  t("random search: %zu method%s on %zu plants (%s)\n", m, m == 1 ? "" : "s", s.plants.size(), c.plants.c_str());
  t("rule: %s\n", c.rule.c_str());

  for (size_t k = 0; k < m; ++k) {
    const auto& ms = s.per_method[k];
    const std::string gain = k < c.gains.size() ? c.gains[k] : "?";
    t("\n%s (%s gain%s): %ld/%ld succeeded (%.1f %%; 95 %% Wilson interval %.1f to %.1f %%)\n",
      ms.method.c_str(), gain.c_str(), c.retuned ? ", re-tuned" : "", ms.successes, ms.runs,
      pct(ms.successes, ms.runs), 100.0 * ms.wilson.lo, 100.0 * ms.wilson.hi);
    t("  failure causes: diverged %ld, blew up %ld, not converged %ld\n", ms.diverged, ms.blew_up,
      ms.not_converged);
    t("  failed: %s\n  diverged: %s\n", numbers(ms.failed, c.list_max).c_str(),
      numbers(ms.diverged_plants, c.list_max).c_str());
    if (c.chapter > 0 && !c.retuned) {
      std::vector<SearchRun> mine;
      for (const auto& r : runs)
        if (r.method == ms.method) mine.push_back(r);
      const Agreement a = compareWithPrinted(mine, c.printed, c.chapter);
      t("  thesis Ch. %d table: printed %d/%d succeeded, failed %s\n", c.chapter, a.printed_success,
        a.plants, numbers(a.printed_failed, c.list_max).c_str());
      t("  success set %s the printed one; failure set ours {%s} vs printed {%s}\n",
        a.ours_failed == a.printed_failed ? "equals" : "differs from", numbers(a.ours_failed, c.list_max).c_str(),
        numbers(a.printed_failed, c.list_max).c_str());
      t("  L2 ours/printed over the %d printed successes: median %.4f, within 5 %%: %d/%d (%.0f %%)\n",
        a.printed_success, a.median_ratio, a.within5, a.printed_success, 100.0 * a.share_within5());
    }
  }

  if (!s.pairs.empty()) {
    t("\npaired comparison on the same plants (McNemar's exact test: two-sided binomial test of the\n"
      "plants where exactly one method succeeds, p = 1/2; mid-p beside it):\n");
    t("  %-18s %-18s %9s %9s %9s %9s %10s %10s\n", "A", "B", "both ok", "A only", "B only", "both fail",
      "p exact", "mid-p");
    for (const auto& p : s.pairs)
      t("  %-18s %-18s %9ld %9ld %9ld %9ld %10.3g %10.3g\n", p.a.c_str(), p.b.c_str(), p.both, p.only_a,
        p.only_b, p.neither, p.test.p_exact, p.test.p_mid);
  }

  t("\nwhere the failures lie (failed runs / plants, per class of the open-loop poles and per %d-quantile\n"
    "bin of each feature over the study's plants; loop: with K_fb):\n", c.bins);
  for (const auto& f : s.features) {
    t("  %-28s %7s", featureTitle(f.feature), "plants");
    for (const auto& name : s.methods) t("  %18s", name.c_str());
    t("\n");
    for (size_t i = 0; i < f.bins.size(); ++i) {
      const auto& b = f.bins[i];
      char label[96];
      if (f.categorical)
        std::snprintf(label, sizeof label, "%s", b.label.c_str());
      else
        std::snprintf(label, sizeof label, "[%.4g, %.4g%s", b.lo, b.hi, i + 1 == f.bins.size() ? "]" : ")");
      t("    %-26s %7ld", label, b.plants);
      for (size_t k = 0; k < m; ++k) {
        char cell[48];
        std::snprintf(cell, sizeof cell, "%ld (%.1f %%)", b.failures[k], pct(b.failures[k], b.plants));
        t("  %18s", cell);
      }
      t("\n");
    }
  }
  return t.str();
}

}  // namespace config
}  // namespace fel
