// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/sim/input_check.hpp"

#include <cmath>

namespace fel {

const char* inputFaultName(InputFault f) {
  switch (f) {
    case InputFault::kNone: return "none";
    case InputFault::kLength: return "wrong_length";
    case InputFault::kNonFinite: return "non_finite";
    case InputFault::kOld: return "old_step";
    case InputFault::kDuplicate: return "duplicate_step";
    case InputFault::kFuture: return "future_step";
    case InputFault::kForeign: return "foreign_publisher";
  }
  return "unknown";
}

InputFault checkVector(const std::vector<double>& v, int expected, bool allow_empty) {
  if (!(v.empty() && allow_empty) && static_cast<long long>(v.size()) != expected) return InputFault::kLength;
  for (double x : v)
    if (!std::isfinite(x)) return InputFault::kNonFinite;
  return InputFault::kNone;
}

InputFault checkStep(unsigned long long step, unsigned long long lowest, unsigned long long highest,
                     bool buffered) {
  if (buffered) return InputFault::kDuplicate;
  if (step < lowest) return InputFault::kOld;
  if (step > highest) return InputFault::kFuture;
  return InputFault::kNone;
}

unsigned long long InputCounts::refuse(const std::string& topic, InputFault f) {
  auto it = refused_.find(topic);
  if (it == refused_.end()) it = refused_.emplace(topic, Row{}).first;
  ++total_;
  return ++it->second[static_cast<size_t>(f)];
}

unsigned long long InputCounts::refused(const std::string& topic, InputFault f) const {
  auto it = refused_.find(topic);
  return it == refused_.end() ? 0 : it->second[static_cast<size_t>(f)];
}

unsigned long long InputCounts::accepted(const std::string& topic) const {
  auto it = accepted_.find(topic);
  return it == accepted_.end() ? 0 : it->second;
}

}  // namespace fel
