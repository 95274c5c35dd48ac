// SPDX-License-Identifier: BSD-3-Clause
// fel_sim tune --E TABLE.csv --T TABLE.csv --E-target 0.002 --T-target 1.5 [--tie first|last]
//              [--E-coeffs a,b,c,d,e] [--T-coeffs a,b,c,d,e] [--n-max 30] [--json FILE]
//              [--points rowmin|all]
// Morita (2022) Ch. 6.4: fits f = a eta^2 + b N^2 + c eta + d N + e to the row minima of a
// max-error table (E) and a settling-time table (T) and inverts the pair for the targets by
// Ferrari's method, checked against the companion-matrix roots (Polynomial::roots). Printed
// coefficients can be given instead of a table (--E-coeffs / --T-coeffs).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "feedback_error_learning/config/config_node.hpp"
#include <nlohmann/json.hpp>

#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/core/lti/polynomial.hpp"
#include "feedback_error_learning/core/studies/update_rule.hpp"
#include "subcommand.hpp"

namespace fel {
namespace sim {

/// Reads a sweep table CSV ('#' comments; header "<label>,N1,N2,..."; rows "eta,v1,v2,...";
/// "inf"/"nan" allowed). @throws config::ConfigError naming the file and line.
SweepTable readSweepTable(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw config::ConfigError(path, "cannot open");
  SweepTable t;
  std::string line;
  int lineno = 0;
  bool header = false;
  std::vector<std::vector<double>> rows;
  auto num = [&](const std::string& s) {
    try {
      size_t pos = 0;
      const double v = std::stod(s, &pos);
      if (pos != s.size()) throw std::invalid_argument(s);
      return v;
    } catch (const std::exception&) {
      throw config::ConfigError(path + ":" + std::to_string(lineno), "not a number: '" + s + "'");
    }
  };
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (!header) {
      for (size_t j = 1; j < cells.size(); ++j) t.n.push_back(num(cells[j]));
      header = true;
      continue;
    }
    if (cells.size() != t.n.size() + 1)
      throw config::ConfigError(path + ":" + std::to_string(lineno),
                                "expected " + std::to_string(t.n.size() + 1) + " cells");
    t.eta.push_back(num(cells[0]));
    std::vector<double> r;
    for (size_t j = 1; j < cells.size(); ++j) r.push_back(num(cells[j]));
    rows.push_back(r);
  }
  if (rows.size() < 5 || t.n.empty()) throw config::ConfigError(path, "needs a header and at least 5 rows");
  t.values.resize(static_cast<int>(rows.size()), static_cast<int>(t.n.size()));
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < t.n.size(); ++j) t.values(static_cast<int>(i), static_cast<int>(j)) = rows[i][j];
  return t;
}

namespace {

struct TuneOptions {
  std::string e_table, t_table, e_coeffs, t_coeffs, json, tie = "first", points = "rowmin";
  double e_target = 0.002, t_target = 1.5, n_max = 30.0;
  bool quiet = false;
};

QuadSurface parseCoeffs(const std::string& s, const char* opt) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string c;
  while (std::getline(ss, c, ',')) {
    try {
      v.push_back(std::stod(c));
    } catch (const std::exception&) {
      throw config::ConfigError(opt, "not a number: '" + c + "'");
    }
  }
  if (v.size() != 5) throw config::ConfigError(opt, "expected 5 coefficients a,b,c,d,e");
  return {v[0], v[1], v[2], v[3], v[4]};
}

nlohmann::json surfaceJson(const QuadSurface& s) {
  return {{"a", s.a}, {"b", s.b}, {"c", s.c}, {"d", s.d}, {"e", s.e}};
}

int runTune(const TuneOptions& o) {
  if (o.e_table.empty() == o.e_coeffs.empty()) throw config::ConfigError("--E", "give exactly one of --E TABLE or --E-coeffs");
  if (o.t_table.empty() == o.t_coeffs.empty()) throw config::ConfigError("--T", "give exactly one of --T TABLE or --T-coeffs");
  if (o.tie != "first" && o.tie != "last") throw config::ConfigError("--tie", "expected first or last");
  if (o.points != "rowmin" && o.points != "all") throw config::ConfigError("--points", "expected rowmin or all");
  const TieBreak tie = o.tie == "last" ? TieBreak::kLast : TieBreak::kFirst;
  QuadSurface Es, Ts;
  double eta_lo = 0.0, eta_hi = 1.0;
  nlohmann::json j;
  auto fromTable = [&](const std::string& path, const char* name) {
    const SweepTable t = readSweepTable(path);
    std::vector<std::array<double, 3>> pts;
    if (o.points == "all") {
      for (int i = 0; i < t.values.rows(); ++i)
        for (int k = 0; k < t.values.cols(); ++k)
          if (std::isfinite(t.values(i, k))) pts.push_back({t.eta[static_cast<size_t>(i)], t.n[static_cast<size_t>(k)], t.values(i, k)});
    } else {
      pts = rowMinima(t, tie);
    }
    eta_lo = *std::min_element(t.eta.begin(), t.eta.end());
    eta_hi = *std::max_element(t.eta.begin(), t.eta.end());
    nlohmann::json p = nlohmann::json::array();
    for (const auto& x : pts) p.push_back({x[0], x[1], x[2]});
    j[name]["points"] = p;
    j[name]["point_rule"] = o.points;
    j[name]["table"] = path;
    return fitQuadSurface(pts);
  };
  Es = o.e_table.empty() ? parseCoeffs(o.e_coeffs, "--E-coeffs") : fromTable(o.e_table, "E");
  Ts = o.t_table.empty() ? parseCoeffs(o.t_coeffs, "--T-coeffs") : fromTable(o.t_table, "T");
  j["E"]["surface"] = surfaceJson(Es);
  j["T"]["surface"] = surfaceJson(Ts);
  const UpdateRuleResult r = invertSurfaces(Es, Ts, o.e_target, o.t_target, o.n_max, eta_lo, eta_hi);
  // Check Ferrari against the companion-matrix roots.
  const auto& q = r.quartic;
  const auto gen = Polynomial({q[0], q[1], q[2], q[3], q[4]}).roots();
  double worst = 0.0;
  for (const auto& c : r.candidates) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& g : gen) best = std::min(best, std::abs(c.eta - g));
    worst = std::max(worst, best / std::max(1e-12, std::abs(c.eta)));
  }
  j["targets"] = {{"E_mr", o.e_target}, {"T_sr", o.t_target}};
  j["N_of_eta"] = {{"A", r.A}, {"B", r.B}, {"C", r.C}};
  j["quartic"] = {q[0], q[1], q[2], q[3], q[4]};
  j["ferrari_vs_companion_max_rel_diff"] = worst;
  nlohmann::json cands = nlohmann::json::array();
  for (const auto& c : r.candidates)
    cands.push_back({{"eta_re", c.eta.real()}, {"eta_im", c.eta.imag()}, {"N_re", c.n.real()},
                     {"N_im", c.n.imag()}, {"accepted", c.accepted}, {"reason", c.reason}});
  j["candidates"] = cands;
  j["found"] = r.found;
  if (r.found) j["result"] = {{"eta", r.eta}, {"N", r.n}, {"N_rounded", r.n_rounded}};
  if (!o.quiet) {
    auto pr = [](const char* n, const QuadSurface& s) {
      std::printf("%s(eta, N) = %.6g eta^2 %+.6g N^2 %+.6g eta %+.6g N %+.6g\n", n, s.a, s.b, s.c, s.d, s.e);
    };
    pr("E", Es);
    pr("T", Ts);
    std::printf("targets E_mr = %g, T_sr = %g\nN = %.6g eta^2 %+.6g eta %+.6g   (6.29)\n", o.e_target,
                o.t_target, r.A, r.B, r.C);
    std::printf("quartic %.6g eta^4 %+.6g eta^3 %+.6g eta^2 %+.6g eta %+.6g = 0   (6.31)\n", q[0], q[1], q[2], q[3], q[4]);
    std::printf("Ferrari vs companion-matrix roots: max relative difference %.2e\n", worst);
    for (const auto& c : r.candidates)
      std::printf("  eta = %.6g%+.3gi  N = %.6g%+.3gi  %s\n", c.eta.real(), c.eta.imag(), c.n.real(),
                  c.n.imag(), c.accepted ? "accepted" : ("rejected: " + c.reason).c_str());
    if (r.found) std::printf("result: eta = %.6g, N = %.4g -> N_eps = %d\n", r.eta, r.n, r.n_rounded);
    else std::printf("result: no admissible (eta, N)\n");
  }
  if (!o.json.empty()) config::writeFileAtomic(o.json, j.dump(2) + "\n");
  return r.found ? kExitOk : kExitFailed;
}

const bool kRegistered = registerSubcommand("tune", [](CLI::App& app) -> Runner {
  auto o = std::make_shared<TuneOptions>();
  app.description("Morita Ch. 6 update rule: fit quadratic surfaces to sweep tables, invert for (E_mr, T_sr)");
  app.add_option("--E", o->e_table, "max-error table CSV (e.g. data/morita/table6_1.csv)");
  app.add_option("--T", o->t_table, "settling-time table CSV (e.g. data/morita/table6_3.csv)");
  app.add_option("--E-coeffs", o->e_coeffs, "E surface coefficients a,b,c,d,e instead of a table");
  app.add_option("--T-coeffs", o->t_coeffs, "T surface coefficients a,b,c,d,e instead of a table");
  app.add_option("--E-target", o->e_target, "target max error E_mr (default 0.002)");
  app.add_option("--T-target", o->t_target, "target settling time T_sr (default 1.5)");
  app.add_option("--tie", o->tie, "row-minimum tie break: first (smallest N) or last");
  app.add_option("--points", o->points, "fit the row minima (rowmin, the thesis's rule) or every cell (all)");
  app.add_option("--n-max", o->n_max, "reject candidates with N above this (default 30)");
  app.add_option("--json", o->json, "also write the result as JSON");
  app.add_flag("--quiet,-q", o->quiet, "print nothing");
  return [o] { return runTune(*o); };
});

}  // namespace
}  // namespace sim
}  // namespace fel
