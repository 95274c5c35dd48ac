// SPDX-License-Identifier: BSD-3-Clause
/// @file search_results.hpp
/// The per-run result CSV of a random search, written by `fel_sim random-search --out` and by
/// `fel_sim merge`, and read back for the report: one row per method and plant,
/// `index,l2_norm,final_rms,max_abs_e,diverged,success,mid_rms,diverged_at,horizon,method,cause,
/// a2,a1,a0,b1,b0,poles,zero,b1_over_a2,loop_pole`. Every field reads back to what was written
/// (a row printed again from its parsed values is the same text).
#pragma once

#include <string>
#include <vector>

#include "feedback_error_learning/config/studies/random_search.hpp"

namespace fel {
namespace config {

/// The header line (without the newline).
const std::string& searchResultHeader();

/// The CSV text: the header, then one line per run, in the order given.
std::string searchResultCsv(const std::vector<SearchRun>& runs);

/// A result CSV read back: its data lines verbatim and the runs they describe (wall = 0).
struct SearchResultTable {
  std::vector<std::string> lines;  ///< without the newline, in file order
  std::vector<SearchRun> runs;     ///< parallel to `lines`
};
/// @param source names the text in errors ("dir/shard-0001-of-0004.csv").
/// @throws ConfigError naming source, line and column on a bad header, field count or value.
SearchResultTable readSearchResultCsv(const std::string& text, const std::string& source);

}  // namespace config
}  // namespace fel
