// SPDX-License-Identifier: BSD-3-Clause
/// @file csv.hpp
/// The small CSV rules shared by the table readers and writers: field splitting and trimming,
/// numbers parsed with the field's position in the message, and the number format of plant
/// tables (exact on reading back).
#pragma once

#include <string>
#include <vector>

namespace fel {
namespace config {

/// `s` without leading and trailing blanks, tabs and carriage returns.
std::string trimField(const std::string& s);
/// The fields of one line split at commas (no quoting), each trimmed.
std::vector<std::string> splitCsvLine(const std::string& line);
/// A number; `where` names the field in the error (e.g. "file.csv:4: a2"). Non-finite values
/// ("inf", "nan") are refused unless `finite_only` is false. @throws ConfigError.
double parseCsvNumber(const std::string& s, const std::string& where, bool finite_only = true);
/// An integer (|v| <= 1e9). @throws ConfigError naming `where`.
int parseCsvInt(const std::string& s, const std::string& where);
/// %.4f when that reads back exactly (the theses' tables have 4 decimals), %.17g otherwise.
std::string exactNumber(double v);

}  // namespace config
}  // namespace fel
