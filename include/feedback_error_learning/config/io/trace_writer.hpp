// SPDX-License-Identifier: BSD-3-Clause
/// @file trace_writer.hpp
/// The trace CSV of a run.
#pragma once

#include <memory>
#include <string>

#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/core/sim/engine.hpp"

namespace fel {
namespace config {

/// A decimated trace as CSV. Columns:
/// t, r_i, w_i, fb_reference_i, y_i, e_i, u_fb_j, u_ff_j, u_j, x_k, theta_l (theta when asked).
/// In memory (csv()), or streamed to a file as it goes (streamTo(), then commit()): then at most
/// kBuffer bytes of rows are held, the rest is in `<path>.tmp.<pid>.<n>` until commit() renames
/// it into place (a killed process leaves that file with the rows written so far).
class TraceWriter {
 public:
  static constexpr size_t kBuffer = 64 << 10;  // a few hundred rows
  TraceWriter(int channels, int inputs, int states, int decimation, int theta_size = 0);
  ~TraceWriter();
  /// From now on, rows go to `path` (header first). @throws std::runtime_error naming the path.
  void streamTo(const std::string& path);
  /// Record step k if k is a multiple of the decimation.
  void add(const StepSignals& s, const Vec* theta = nullptr);
  std::string header() const;
  /// The whole CSV (in memory only). @throws std::logic_error when streaming.
  std::string csv() const;
  /// Streaming: writes what is buffered and puts the file in place. @throws std::runtime_error.
  void commit();
  size_t rows() const { return rows_; }

 private:
  int m_, n_, nx_, dec_, nth_;
  size_t rows_ = 0;
  std::string body_;
  std::unique_ptr<StreamingFile> file_;
};

}  // namespace config
}  // namespace fel
