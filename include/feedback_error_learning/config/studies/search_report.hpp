// SPDX-License-Identifier: BSD-3-Clause
/// @file search_report.hpp
/// The printed report of a random-search study, a function of its result rows only (as read
/// back from the result CSV), so `fel_sim random-search` and `fel_sim merge` of its shards
/// print the same text: per method the success count and rate with the 95 % Wilson interval,
/// the failure causes and the failed plants, the agreement with a thesis table; McNemar's
/// paired comparison of every two methods; and where the failures lie over the plant features.
#pragma once

#include <string>
#include <vector>

#include "feedback_error_learning/config/studies/random_search.hpp"

namespace fel {
namespace config {

struct SearchReportContext {
  std::string plants;              ///< where the plants come from (a file, or the --generate draw)
  std::vector<std::string> gains;  ///< the gain type of each method, in the rows' method order
  bool retuned = false;
  std::string rule;                ///< the success rule, SuccessRule::describe()
  int chapter = 0;                 ///< > 0 (and not retuned): compare with this printed table
  std::vector<PrintedResult> printed;
  size_t list_max = 50;            ///< plant numbers listed per line at most
  int bins = 5;                    ///< quantile bins of the continuous features
};

/// @throws Error if the methods did not run on the same plants.
std::string searchReport(const std::vector<SearchRun>& runs, const SearchReportContext& c);

}  // namespace config
}  // namespace fel
