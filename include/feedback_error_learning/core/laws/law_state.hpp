// SPDX-License-Identifier: BSD-3-Clause
/// @file law_state.hpp
/// The dynamic state of a law or of the compensator as named matrix blocks (what a checkpoint
/// needs beyond the learned parameters so that a restored law goes on bit for bit): StateWriter
/// fills the blocks, StateReader takes them back, checking every size and that no block is
/// unknown or missing, and names the block in its Error.
#pragma once

#include <map>
#include <memory>
#include <set>
#include <string>

#include "feedback_error_learning/core/types.hpp"

namespace fel {

using StateBlocks = std::map<std::string, Mat>;

class StateWriter {
 public:
  StateWriter(StateBlocks& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
  void mat(const std::string& name, const Mat& m) { out_[prefix_ + name] = m; }
  void vec(const std::string& name, const Vec& v) { out_[prefix_ + name] = Mat(v); }
  void scalar(const std::string& name, double x) { out_[prefix_ + name] = Mat::Constant(1, 1, x); }
  StateWriter sub(const std::string& prefix) const { return StateWriter(out_, prefix_ + prefix); }

 private:
  StateBlocks& out_;
  std::string prefix_;
};

class StateReader {
 public:
  /// `owner` names the owner in errors ("law 'pit_fel'", "compensator").
  StateReader(const StateBlocks& in, std::string owner, std::string prefix = "")
      : in_(in), owner_(std::move(owner)), prefix_(std::move(prefix)), used_(std::make_shared<std::set<std::string>>()) {}
  /// @throws Error naming the block when it is absent or not rows x cols.
  const Mat& mat(const std::string& name, long rows, long cols) const;
  Vec vec(const std::string& name, long n) const { return mat(name, n, 1).col(0); }
  double scalar(const std::string& name) const { return mat(name, 1, 1)(0, 0); }
  bool has(const std::string& name) const { return in_.count(prefix_ + name) > 0; }
  StateReader sub(const std::string& prefix) const;
  /// @throws Error naming the first block under this reader's prefix that nothing read.
  void finish() const;

 private:
  const StateBlocks& in_;
  std::string owner_, prefix_;
  std::shared_ptr<std::set<std::string>> used_;
};

}  // namespace fel
