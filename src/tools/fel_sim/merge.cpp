// SPDX-License-Identifier: BSD-3-Clause
// fel_sim merge DIR... --out OUT: puts the shards of one study (fel_sim random-search|sweep
// --shard K/N) together into the files and the report of the whole run, after checking that
// they belong to one study and cover it exactly once.
#include <algorithm>
#include <cstdio>
#include <memory>

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/config/studies/shard_set.hpp"
#include "study.hpp"

namespace fel {
namespace sim {
namespace {

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out;
  bool quiet = false;
};

int runMerge(const MergeOptions& o) {
  const std::vector<config::ShardPart> parts = config::collectShards(o.dirs);
  const config::ShardManifest& first = parts.front().manifest;
  const StudyKind* kind = findStudy(first.study);
  if (!kind) throw config::ConfigError(first.path + ": study", "'" + first.study + "' is not a study of this fel_sim");
  // Rebuild the study from its stored arguments, exactly as the shards parsed them.
  CLI::App app{"fel_sim " + first.study};
  StudyCli cli;
  StudyFactory factory = kind->setup(app, cli);
  addStudyOptions(app, cli);
  std::vector<std::string> args;
  for (auto it = first.args.rbegin(); it != first.args.rend(); ++it)
    if (!it->empty()) args.push_back(*it);  // CLI11 wants them reversed (and drops empty ones)
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    throw config::ConfigError(first.path + ": args", std::string("this fel_sim cannot parse them: ") + e.what());
  }
  std::unique_ptr<Study> study = factory();
  const std::string hash = configurationHash(app, *kind, *study);
  if (hash != first.configuration_hash)
    throw config::ConfigError(first.path, "the study has changed since its shards ran: its configuration hash is now " +
                                              hash + ", the manifests say " + first.configuration_hash +
                                              " (an input file, or fel_sim itself, differs); run the shards again");
  if (study->units() != first.units)
    throw config::ConfigError(first.path + ": units", "the study now has " + std::to_string(study->units()) + " units");
  const std::string csv = study->assemble(parts);
  const std::string report = study->finish(csv, o.out, true);
  if (o.quiet) return kExitOk;
  double total = 0.0, longest = 0.0, cpu = 0.0;
  for (const auto& p : parts) {
    total += p.manifest.wall_seconds * p.manifest.threads;
    longest = std::max(longest, p.manifest.wall_seconds);
    cpu = cpu < 0.0 || p.manifest.cpu_seconds < 0.0 ? -1.0 : cpu + p.manifest.cpu_seconds;
  }
  char used[64] = "";
  if (cpu >= 0.0) std::snprintf(used, sizeof used, ", %.1f s CPU", cpu);
  std::printf("merged %zu shards of %s (%zu units, %zu rows; shards: %.1f s wall x threads%s, the longest %.1f s "
              "wall)\n%s",
              parts.size(), first.study.c_str(), first.units, csvDataLines(csv).size(), total, used, longest,
              report.c_str());
  return kExitOk;
}

const bool kRegistered = registerSubcommand("merge", [](CLI::App& app) -> Runner {
  auto o = std::make_shared<MergeOptions>();
  app.description(
      "Merge the shards of one study (random-search or sweep run with --shard K/N) into the files and report of "
      "the whole run; refuses missing, duplicate and foreign shards");
  app.add_option("dirs", o->dirs, "directories with shard manifests (shard-*.json), or manifest files")->required();
  app.add_option("--out,-o", o->out, "the study's --out: random-search: the result CSV (report: <out>_report.txt); "
                 "sweep: the output directory")->required();
  app.add_flag("--quiet,-q", o->quiet, "print nothing");
  return [o] { return runMerge(*o); };
});

}  // namespace
}  // namespace sim
}  // namespace fel
