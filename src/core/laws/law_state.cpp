// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/law_state.hpp"

namespace fel {

const Mat& StateReader::mat(const std::string& name, long rows, long cols) const {
  const std::string key = prefix_ + name;
  auto it = in_.find(key);
  if (it == in_.end()) throw Error(owner_ + ": state block '" + key + "' is missing");
  if (it->second.rows() != rows || it->second.cols() != cols)
    throw Error(owner_ + ": state block '" + key + "' must be " + std::to_string(rows) + "x" + std::to_string(cols) +
                " (got " + std::to_string(it->second.rows()) + "x" + std::to_string(it->second.cols()) + ")");
  if (!it->second.allFinite()) throw Error(owner_ + ": state block '" + key + "' is not finite");
  used_->insert(key);
  return it->second;
}

StateReader StateReader::sub(const std::string& prefix) const {
  StateReader r(in_, owner_, prefix_ + prefix);
  r.used_ = used_;
  return r;
}

void StateReader::finish() const {
  for (const auto& kv : in_)
    if (kv.first.compare(0, prefix_.size(), prefix_) == 0 && !used_->count(kv.first))
      throw Error(owner_ + ": unknown state block '" + kv.first + "'");
}

}  // namespace fel
