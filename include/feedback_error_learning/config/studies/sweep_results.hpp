// SPDX-License-Identifier: BSD-3-Clause
/// @file sweep_results.hpp
/// The result files of `fel_sim sweep`: the per-cell CSV (`cells.csv`, one row per grid cell,
/// what a shard writes and `fel_sim merge` puts together) and the per-metric tables (rows = x
/// values, columns = y values, the layout of Morita's Tables 6.1-6.4 that `fel_sim tune` reads).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace fel {
namespace config {

/// The grid of a sweep: cell k (0-based) is x_values[k / ny], y_values[k % ny].
struct SweepGrid {
  std::string experiment;  ///< the experiment file as given (named in the tables' comment)
  std::string x_key, y_key;
  std::vector<std::string> x_values, y_values;
  std::vector<std::string> metrics;  ///< the experiment's metric names, in order
  size_t cells() const { return x_values.size() * y_values.size(); }
};

/// `cell,x,y,<metric>...` (cell 1-based), one row per entry of `cells` (0-based), with
/// `values[i]` the metrics of cells[i] at 17 significant digits (they read back exactly).
std::string sweepCellsCsv(const SweepGrid& g, const std::vector<size_t>& cells,
                          const std::vector<std::vector<double>>& values);

struct SweepCellRow {
  size_t cell = 0;  ///< 0-based
  std::vector<double> values;
  std::string line;  ///< verbatim, without the newline
};
/// @throws ConfigError naming source, line and column on a bad header or row (a cell outside
/// the grid, axis values that are not the grid's, a field that is not a number).
std::vector<SweepCellRow> readSweepCellsCsv(const std::string& text, const SweepGrid& g,
                                            const std::string& source);

/// The table of metric `metric`: a '#' comment, the header `x,<y values>`, one row per x
/// value (%.6g; a diverged run's inf as "inf"). `values[k]` are the metrics of cell k.
std::string sweepTableCsv(const SweepGrid& g, size_t metric, const std::vector<std::vector<double>>& values);

}  // namespace config
}  // namespace fel
