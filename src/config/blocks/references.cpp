// SPDX-License-Identifier: BSD-3-Clause
// YAML of the reference channels (`reference.type`, or each of `reference.channels`; also the
// forms of `plant.disturbance`): sine, constant, step, multisine (alias sum_of_sines), square,
// m_sequence. Keys and defaults: doc/configuration.md ("reference").
#include <cstdint>

#include "feedback_error_learning/config/parsers.hpp"
#include "feedback_error_learning/config/registry.hpp"
#include "feedback_error_learning/core/references/reference.hpp"
#include "feedback_error_learning/core/references/constant.hpp"
#include "feedback_error_learning/core/references/m_sequence.hpp"
#include "feedback_error_learning/core/references/multisine.hpp"
#include "feedback_error_learning/core/references/sine.hpp"
#include "feedback_error_learning/core/references/square.hpp"
#include "feedback_error_learning/core/references/step.hpp"

namespace fel {
namespace config {
namespace {

std::unique_ptr<ReferenceChannel> makeSine(const ConfigNode& n) {
  n.allowKeys({"type", "amplitude", "frequency", "period", "phase", "offset"});
  SineReference::Params p;
  p.amplitude = n.get("amplitude", p.amplitude);
  p.frequency = parseFrequency(n, p.frequency);
  p.phase = n.get("phase", p.phase);
  p.offset = n.get("offset", p.offset);
  return n.wrap([&] { return std::unique_ptr<ReferenceChannel>(new SineReference(p)); });
}

std::unique_ptr<ReferenceChannel> makeConstant(const ConfigNode& n) {
  n.allowKeys({"type", "value"});
  return std::make_unique<ConstantReference>(n.get("value", 0.0));
}

std::unique_ptr<ReferenceChannel> makeStep(const ConfigNode& n) {
  n.allowKeys({"type", "amplitude", "time", "offset"});
  StepReference::Params p;
  p.amplitude = n.get("amplitude", p.amplitude);
  p.time = n.get("time", p.time);
  p.offset = n.get("offset", p.offset);
  return n.wrap([&] { return std::unique_ptr<ReferenceChannel>(new StepReference(p)); });
}

// multisine and its alias sum_of_sines: components [{amplitude, frequency | period, phase}].
std::unique_ptr<ReferenceChannel> makeMultisine(const ConfigNode& n) {
  n.allowKeys({"type", "components", "offset"});
  MultisineReference::Params p;
  const ConfigNode cs = n["components"];
  if (!cs.isSequence() || cs.size() == 0) cs.fail("expected a non-empty list of {amplitude, frequency|period, phase}");
  for (size_t i = 0; i < cs.size(); ++i) {
    const ConfigNode c = cs.at(i);
    c.allowKeys({"amplitude", "frequency", "period", "phase"});
    MultisineReference::Component k;
    k.amplitude = c.get("amplitude", k.amplitude);
    k.frequency = parseFrequency(c);  // required per component
    k.phase = c.get("phase", k.phase);
    p.components.push_back(k);
  }
  p.offset = n.get("offset", p.offset);
  return n.wrap([&] { return std::unique_ptr<ReferenceChannel>(new MultisineReference(p)); });
}

std::unique_ptr<ReferenceChannel> makeSquare(const ConfigNode& n) {
  n.allowKeys({"type", "amplitude", "period", "duty", "offset", "delay"});
  SquareReference::Params p;
  p.amplitude = n.get("amplitude", p.amplitude);
  p.period = n["period"].asDouble();
  p.duty = n.get("duty", p.duty);
  p.offset = n.get("offset", p.offset);
  p.delay = n.get("delay", p.delay);
  return n.wrap([&] { return std::unique_ptr<ReferenceChannel>(new SquareReference(p)); });
}

std::unique_ptr<ReferenceChannel> makeMSequence(const ConfigNode& n) {
  n.allowKeys({"type", "bits", "taps", "hold", "amplitude", "offset", "seed"});
  MSequenceReference::Params p;
  p.bits = n.get("bits", p.bits);
  if (p.bits < 2 || p.bits > 24) n["bits"].fail("must be in [2, 24]");
  p.taps = n.has("taps") ? n["taps"].asInt() : n.wrap([&] { return MSequenceReference::defaultTaps(p.bits); });
  p.hold = n["hold"].asDouble();
  p.amplitude = n.get("amplitude", p.amplitude);
  p.offset = n.get("offset", p.offset);
  if (n.has("seed")) {
    const int s = n["seed"].asInt();
    if (s < 1) n["seed"].fail("must be in [1, 2^bits - 1]");
    p.seed = static_cast<std::uint32_t>(s);
  }
  return n.wrap([&] { return std::unique_ptr<ReferenceChannel>(new MSequenceReference(p)); });
}

const bool kRegistered =
    registerReference("sine", makeSine) && registerReference("constant", makeConstant) &&
    registerReference("step", makeStep) && registerReference("multisine", makeMultisine) &&
    registerReference("sum_of_sines", makeMultisine) && registerReference("square", makeSquare) &&
    registerReference("m_sequence", makeMSequence);

}  // namespace
}  // namespace config
}  // namespace fel
