// SPDX-License-Identifier: BSD-3-Clause
/// @file guard.hpp
/// The `compensator.guard` section -> fel::GuardParams (learning_guard.hpp); keys and defaults
/// in doc/configuration.md.
#pragma once

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/core/laws/learning_guard.hpp"

namespace fel {
namespace config {

/// `n` may be undefined (the defaults). @throws ConfigError naming compensator.guard.<key>.
GuardParams parseGuard(const ConfigNode& n);

}  // namespace config
}  // namespace fel
