// SPDX-License-Identifier: BSD-3-Clause
/// @file size_limits.hpp
/// The bounds on sizes that a parameter, a request or a file can make large (issue #11,
/// "sizes"): each value a configuration may ask for is checked against one of these before
/// anything is allocated, and refused with an error naming its key. One definition here, so
/// that fel_sim, the ROS nodes and the tests use the same figures (doc/configuration.md,
/// "Size bounds").
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace fel {
namespace limits {

/// simulation.Ts [s]: a control period below a microsecond is a typo (1e-300 would ask for
/// 1e300 steps).
constexpr double kMinTs = 1e-6;
/// horizon / Ts: a billion steps is 11.6 days at 1 ms (a day is 8.64e7).
constexpr double kMaxSteps = 1e9;
/// Degree of any polynomial of the configuration (prefilter L, f, ell, transfer functions).
/// The shipped experiments use at most 4; the prefilter's state is its degree times the
/// channels, and VFEL's regressor grows with it.
constexpr int kMaxPolynomialDegree = 20;
/// Hidden neurons of one network (Morita uses 10).
constexpr int kMaxHidden = 10000;
/// N_eps: learning updates per sample while |e| > epsilon (Morita uses 1 to 20).
constexpr int kMaxNEpsilon = 1000;
/// Cells of a `fel_sim sweep` grid (x values times y values); each cell is one run.
constexpr double kMaxSweepCells = 1e5;
/// Plants of `fel_sim random-search --generate N` (the thesis draws 1000).
constexpr int kMaxRandomPlants = 1000000;
/// Entries of a topic list (recorder.topics).
constexpr std::size_t kMaxTopics = 1000;
/// A YAML file (experiment or summary.json) read by the config layer.
constexpr std::size_t kMaxYamlFileBytes = 16u << 20;  // 16 MiB
/// Nodes of a YAML document counted with every alias expanded (an "alias bomb" of 1.6 kB can
/// stand for 10^9 nodes). The largest shipped experiment has about 300.
constexpr std::size_t kMaxYamlNodes = 1000000;

/// A bound or a refused value in a message ("1e+09", "0.001", "12345").
inline std::string show(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace limits
}  // namespace fel
