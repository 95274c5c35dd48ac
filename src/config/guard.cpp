// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/guard.hpp"

namespace fel {
namespace config {

namespace {
void parseBounds(const ConfigNode& n, GuardBounds& b) {
  b.theta = n.get("theta_bound", b.theta);
  b.u_ff = n.get("u_ff_bound", b.u_ff);
  b.epsilon = n.get("epsilon_bound", b.epsilon);
}
}  // namespace

GuardParams parseGuard(const ConfigNode& n) {
  GuardParams p;
  if (!n.defined()) return p;
  if (!n.isMap()) n.fail("expected a map (enabled, checkpoint_steps, theta_bound, u_ff_bound, epsilon_bound, laws)");
  n.allowKeys({"enabled", "checkpoint_steps", "theta_bound", "u_ff_bound", "epsilon_bound", "laws"});
  p.enabled = n.get("enabled", p.enabled);
  const int cs = n.get("checkpoint_steps", static_cast<int>(p.checkpoint_steps));
  if (cs < 1) n["checkpoint_steps"].fail("must be >= 1 [updates]");
  p.checkpoint_steps = static_cast<unsigned long long>(cs);
  parseBounds(n, p.defaults);
  const ConfigNode laws = n.optional("laws");
  if (laws.defined()) {
    if (!laws.isMap()) laws.fail("expected a map from law id to {theta_bound, u_ff_bound, epsilon_bound}");
    for (const auto& id : laws.keys()) {
      const ConfigNode l = laws[id];
      l.allowKeys({"theta_bound", "u_ff_bound", "epsilon_bound"});
      GuardBounds b = p.defaults;  // the section's bounds, then the law's own keys
      parseBounds(l, b);
      p.laws[id] = b;
    }
  }
  n.wrap([&] {
    p.validate();
    return 0;
  });
  return p;
}

}  // namespace config
}  // namespace fel
