// SPDX-License-Identifier: BSD-3-Clause
// fel_sim true-params <experiment.yaml> [--law ID] [--set key=value]...
// Prints Theta_0 of every configured linear FEL law and the transfer-function identity check
// (learned FF at Theta_0 equals P^{-1} W, or P~^{-1} W for VFEL).
#include <cstdio>
#include <memory>

#include "feedback_error_learning/config/true_values.hpp"
#include "subcommand.hpp"

namespace fel {
namespace sim {
namespace {

struct Options {
  std::string file, law;
  std::vector<std::string> sets;
};

int run(const Options& o) {
  YAML::Node root = config::loadYamlFile(o.file);
  for (const auto& s : o.sets) config::applyOverride(root, s);
  const config::Experiment ex = config::loadExperiment(root, o.file);
  const auto reports = config::trueValuesFor(ex, o.law);
  if (reports.empty()) std::printf("%s: no linear FEL law configured\n", o.file.c_str());
  bool ok = true;
  for (const auto& r : reports) {
    std::printf("%s: %d parameters, target %s, %s (nullity %d), identity residual %.3g, identity error %.3g: %s\n",
                r.law.c_str(), r.num_parameters, r.target.c_str(),
                r.values.nullity == 0 ? "unique" : "NOT unique (min-norm shown)", r.values.nullity,
                r.values.residual, r.identity_error, r.identity_error < 1e-8 ? "HOLDS" : "FAILS");
    for (int i = 0; i < r.values.theta.rows(); ++i) {
      std::printf("  row %d:", i);
      for (int j = 0; j < r.values.theta.cols(); ++j)
        std::printf(" %s=%.10g", r.labels[static_cast<size_t>(j)].c_str(), r.values.theta(i, j));
      std::printf("\n");
    }
    ok = ok && r.identity_error < 1e-8;
  }
  return ok ? kExitOk : kExitFailed;
}

const bool kRegistered = registerSubcommand("true-params", [](CLI::App& app) -> Runner {
  auto o = std::make_shared<Options>();
  app.description("Print the true parameters Theta_0 of the linear FEL laws and the identity check");
  app.add_option("experiment", o->file, "experiment YAML")->required();
  app.add_option("--law,-l", o->law, "only this law id");
  app.add_option("--set,-s", o->sets, "override a key (repeatable)");
  return [o] { return run(*o); };
});

}  // namespace
}  // namespace sim
}  // namespace fel
