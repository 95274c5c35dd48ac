// SPDX-License-Identifier: BSD-3-Clause
/// @file parsers.hpp
/// Parsers of the value forms that several blocks share: transfer functions and matrices,
/// state space, integrator and hold choices, frequency-or-period, per-channel vectors. Each has
/// one definition here, so a rule (e.g. "a frequency must be > 0") is the same for every block.
#pragma once

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/core/lti/state_space.hpp"
#include "feedback_error_learning/core/lti/transfer_function.hpp"
#include "feedback_error_learning/core/plants/plant.hpp"

namespace fel {
namespace config {

/// {num: [...], den: [...]} or a number (a static gain).
TransferFunction parseTf(const ConfigNode& n);
/// A TF matrix: a SISO spec, {diag: [spec, ...]} or a list of rows of specs. A SISO spec with
/// `broadcast` > 1 becomes the diagonal broadcast x broadcast matrix.
TfMatrix parseTfMatrix(const ConfigNode& n, int broadcast = 1);
/// {A, B, C, D?}; a flat C list is one row.
StateSpace parseSs(const ConfigNode& n);
/// `integrator: zoh | rk4` of a plant (absent: zoh).
Integrator parseIntegrator(const ConfigNode& n);
/// `zoh | foh` (absent: `absent`), e.g. a controller's `discretization` or a law's
/// `regressor_hold`.
Hold parseHold(const ConfigNode& n, Hold absent = Hold::kZoh);
/// The frequency [Hz] of a map that gives `frequency` [Hz] or `period` [s] (not both), > 0 either
/// way. Absent both: `def` if it is > 0, else the error "missing 'frequency'".
double parseFrequency(const ConfigNode& n, double def = 0.0);
/// A number (broadcast to m channels) or a list of m numbers.
Vec perChannel(const ConfigNode& n, int m);
/// A non-empty list of at most limits::kMaxTopics strings (e.g. recorder.topics), each
/// non-empty. @throws ConfigError naming the list or the entry.
std::vector<std::string> parseNameList(const ConfigNode& n);

}  // namespace config
}  // namespace fel
