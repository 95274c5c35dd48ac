// SPDX-License-Identifier: BSD-3-Clause
/// @file run_size.hpp
/// What a run will hold in memory and write to disk, estimated from its configuration before it
/// starts, and refused with an error naming `simulation.horizon` when it does not fit (issue
/// #11, "sizes"): the per-step histories (simulation.record_history) against the machine's
/// memory, the trace (streamed to disk as it goes) against the free space of its output
/// directory. fel_sim run and the recorder node use it.
#pragma once

#include <string>

#include "feedback_error_learning/core/sim/engine.hpp"

namespace fel {
namespace config {

/// The shape of a run's outputs.
struct RunSize {
  unsigned long long steps = 0;
  int channels = 1, inputs = 1, states = 0, theta = 0;
  int decimation = 1;
  bool history = true;  ///< simulation.record_history: 5 m + 3 n doubles per step in memory
  bool trace = true;    ///< a trace.csv is assembled and written

  /// Columns of trace.csv (TraceWriter): t, r, w, fb_reference, y, e, u_fb, u_ff, u, x, theta.
  int traceColumns() const { return 1 + 5 * channels + 3 * inputs + states + theta; }
  /// An upper estimate of trace.csv's size: each number at most 25 bytes (",%.17g").
  unsigned long long traceBytes() const;
  /// The histories of record_history: 8 bytes per signal entry.
  unsigned long long historyBytes() const;
};

/// Bytes available to an unprivileged writer on the file system of `dir` (or of its nearest
/// existing ancestor, the directory is made later); ~0ULL when it cannot be told.
unsigned long long freeBytes(const std::string& dir);
/// Physical memory of the machine [bytes]; ~0ULL when it cannot be told.
unsigned long long physicalMemory();

/// @throws ConfigError at "simulation.horizon" naming the sizes when the histories and the
/// trace exceed `memory`, or the trace exceeds `free_disk` (the free bytes of `out_dir`, named
/// in the message).
void checkRunSize(const RunSize& s, const std::string& out_dir, unsigned long long memory,
                  unsigned long long free_disk);
/// The same against this machine: physicalMemory() and freeBytes(out_dir).
void checkRunSize(const RunSize& s, const std::string& out_dir);

}  // namespace config
}  // namespace fel
