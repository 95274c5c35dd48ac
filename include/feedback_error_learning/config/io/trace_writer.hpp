// SPDX-License-Identifier: BSD-3-Clause
/// @file trace_writer.hpp
/// The trace CSV of a run.
#pragma once

#include <string>

#include "feedback_error_learning/core/sim/engine.hpp"

namespace fel {
namespace config {

/// Accumulates a decimated trace in memory and writes it as CSV. Columns:
/// t, r_i, w_i, fb_reference_i, y_i, e_i, u_fb_j, u_ff_j, u_j, x_k, theta_l (theta when asked).
class TraceWriter {
 public:
  TraceWriter(int channels, int inputs, int states, int decimation, int theta_size = 0);
  /// Record step k if k is a multiple of the decimation.
  void add(const StepSignals& s, const Vec* theta = nullptr);
  std::string header() const;
  std::string csv() const;
  size_t rows() const { return rows_; }

 private:
  int m_, n_, nx_, dec_, nth_;
  size_t rows_ = 0;
  std::string body_;
};

}  // namespace config
}  // namespace fel
