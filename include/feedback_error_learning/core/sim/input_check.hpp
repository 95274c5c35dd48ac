// SPDX-License-Identifier: BSD-3-Clause
/// @file input_check.hpp
/// The checks every node applies to a message before it uses it (issue #11, "every input
/// checked"), ROS-free so that the rules are written once: a vector field's length against the
/// configured dimension, NaN / Inf, and the step against what the node expects (old: already
/// consumed; duplicate: already buffered; future: beyond the node's window or the horizon).
/// A refused message is counted per topic and cause (InputCounts) and dropped; the node goes on
/// with the last good value.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

namespace fel {

/// Why a message is refused.
enum class InputFault { kNone = -1, kLength = 0, kNonFinite, kOld, kDuplicate, kFuture, kForeign };
constexpr int kNumInputFaults = 6;
/// "wrong_length", "non_finite", "old_step", "duplicate_step", "future_step", "foreign_publisher".
const char* inputFaultName(InputFault f);

/// A vector field: kLength unless it has `expected` entries (or is empty and `allow_empty`),
/// kNonFinite if an entry is NaN or Inf, else kNone.
InputFault checkVector(const std::vector<double>& v, int expected, bool allow_empty = false);

/// The step window a node accepts: steps in [lowest, highest] (highest already clipped to the
/// last step of the run). `buffered`: a message of that step is already held or was the last
/// one used (kDuplicate, tested first); below the window kOld, above it kFuture.
InputFault checkStep(unsigned long long step, unsigned long long lowest, unsigned long long highest,
                     bool buffered);

/// Refused messages per topic and cause, and accepted messages per topic.
class InputCounts {
 public:
  using Row = std::array<unsigned long long, kNumInputFaults>;
  void accept(const std::string& topic) { ++accepted_[topic]; }
  /// Returns the new count of (topic, fault).
  unsigned long long refuse(const std::string& topic, InputFault f);
  unsigned long long refused(const std::string& topic, InputFault f) const;
  unsigned long long refusedTotal() const { return total_; }
  unsigned long long accepted(const std::string& topic) const;
  const std::map<std::string, Row>& refusedTable() const { return refused_; }

 private:
  std::map<std::string, Row> refused_;
  std::map<std::string, unsigned long long> accepted_;
  unsigned long long total_ = 0;
};

}  // namespace fel
