// SPDX-License-Identifier: BSD-3-Clause
// YAML of fb_only (`compensator.laws.fb_only`), the law every compensator has (makeCompensator
// adds it when the YAML does not). The learning families register in linear_laws.cpp
// (Noguchi's FEL family) and neural_laws.cpp (Morita's NN laws).
#include "feedback_error_learning/config/registry.hpp"
#include "feedback_error_learning/core/laws/fb_only.hpp"

namespace fel {
namespace config {
namespace {

std::unique_ptr<LearningLaw> makeFbOnly(const ConfigNode& n, const LawContext& c) {
  n.allowKeys({"use_prefilter"});
  return std::make_unique<FbOnlyLaw>(c.channels, c.inputs, n.get("use_prefilter", true));
}

const bool kRegistered = registerLaw("fb_only", makeFbOnly);

}  // namespace
}  // namespace config
}  // namespace fel
