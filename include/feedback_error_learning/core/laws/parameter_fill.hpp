// SPDX-License-Identifier: BSD-3-Clause
/// @file parameter_fill.hpp
/// The steady state of LearningLaw::parametersInto (issue #12: the divergence guard's periodic
/// checkpoint copies the parameter blocks without allocating). A law offers its blocks one by
/// one, each named by a prefix and a name ("joint1." + "W"); while the map already holds that
/// block with that shape, the value is copied into it in place (no allocation: the key is
/// compared piece by piece, the matrix keeps its storage). complete() then says whether every
/// block of the map was offered and found; if not (the first call, or a layout that changed),
/// the law rebuilds the map from parameters().
#pragma once

#include <map>
#include <string>
#include <string_view>

#include "feedback_error_learning/core/types.hpp"

namespace fel {

class ParameterFill {
 public:
  explicit ParameterFill(std::map<std::string, Mat>& out) : out_(out) {}

  /// Block prefix + name with value `v` (any Eigen matrix or vector expression).
  template <class Derived>
  void block(std::string_view prefix, std::string_view name, const Eigen::MatrixBase<Derived>& v) {
    ++offered_;
    if (!ok_) return;
    Mat* slot = find(prefix, name);
    if (!slot || slot->rows() != v.rows() || slot->cols() != v.cols()) {
      ok_ = false;
      return;
    }
    *slot = v;  // same shape: no allocation
  }

  /// Every block of the map was offered once and copied in place (and no other was offered).
  bool complete() const { return ok_ && offered_ == out_.size(); }

 private:
  /// The block named prefix + name (a linear search: a law has a few dozen blocks at most, and
  /// std::map<std::string, ...> has no lookup without building a std::string).
  Mat* find(std::string_view prefix, std::string_view name) {
    for (auto& kv : out_) {
      const std::string& k = kv.first;
      if (k.size() == prefix.size() + name.size() && k.compare(0, prefix.size(), prefix) == 0 &&
          k.compare(prefix.size(), name.size(), name) == 0)
        return &kv.second;
    }
    return nullptr;
  }

  std::map<std::string, Mat>& out_;
  size_t offered_ = 0;
  bool ok_ = true;
};

}  // namespace fel
