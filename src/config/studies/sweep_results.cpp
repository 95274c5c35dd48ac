// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/studies/sweep_results.hpp"

#include <cstdio>
#include <sstream>

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/config/io/csv.hpp"

namespace fel {
namespace config {

namespace {

std::string header(const SweepGrid& g) {
  std::string h = "cell,x,y";
  for (const auto& m : g.metrics) h += "," + m;
  return h;
}

}  // namespace

std::string sweepCellsCsv(const SweepGrid& g, const std::vector<size_t>& cells,
                          const std::vector<std::vector<double>>& values) {
  std::string s = header(g) + "\n";
  const size_t ny = g.y_values.size();
  for (size_t i = 0; i < cells.size(); ++i) {
    const size_t k = cells[i];
    s += std::to_string(k + 1) + "," + g.x_values[k / ny] + "," + g.y_values[k % ny];
    for (double v : values[i]) {
      char buf[40];
      std::snprintf(buf, sizeof buf, ",%.17g", v);
      s += buf;
    }
    s += "\n";
  }
  return s;
}

std::vector<SweepCellRow> readSweepCellsCsv(const std::string& text, const SweepGrid& g,
                                            const std::string& source) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || trimField(line) != header(g))
    throw ConfigError(source + ":1", "expected the header '" + header(g) + "'");
  std::vector<SweepCellRow> out;
  const size_t ny = g.y_values.size(), nf = 3 + g.metrics.size();
  int no = 1;
  while (std::getline(in, line)) {
    ++no;
    if (trimField(line).empty()) continue;
    const std::string at = source + ":" + std::to_string(no);
    const auto f = splitCsvLine(line);
    if (f.size() != nf)
      throw ConfigError(at, "expected " + std::to_string(nf) + " fields, found " + std::to_string(f.size()));
    const int cell = parseCsvInt(f[0], at + ": cell");
    if (cell < 1 || static_cast<size_t>(cell) > g.cells())
      throw ConfigError(at + ": cell", std::to_string(cell) + " is not a cell of the " +
                                           std::to_string(g.x_values.size()) + " x " + std::to_string(ny) + " grid");
    SweepCellRow r;
    r.cell = static_cast<size_t>(cell - 1);
    if (f[1] != g.x_values[r.cell / ny] || f[2] != g.y_values[r.cell % ny])
      throw ConfigError(at, "cell " + f[0] + " is (" + g.x_values[r.cell / ny] + ", " + g.y_values[r.cell % ny] +
                                ") in this sweep, the row says (" + f[1] + ", " + f[2] + ")");
    for (size_t m = 0; m < g.metrics.size(); ++m)
      r.values.push_back(parseCsvNumber(f[3 + m], at + ": " + g.metrics[m], false));
    r.line = line;
    out.push_back(std::move(r));
  }
  return out;
}

std::string sweepTableCsv(const SweepGrid& g, size_t metric, const std::vector<std::vector<double>>& values) {
  std::string csv = "# fel_sim sweep " + g.experiment + ": metric " + g.metrics[metric] + "; rows " + g.x_key +
                    ", columns " + g.y_key + "\n" + "x";
  for (const auto& v : g.y_values) csv += "," + v;
  csv += "\n";
  const size_t ny = g.y_values.size();
  for (size_t i = 0; i < g.x_values.size(); ++i) {
    csv += g.x_values[i];
    for (size_t j = 0; j < ny; ++j) {
      char buf[40];
      std::snprintf(buf, sizeof buf, ",%.6g", values[i * ny + j][metric]);
      csv += buf;
    }
    csv += "\n";
  }
  return csv;
}

}  // namespace config
}  // namespace fel
