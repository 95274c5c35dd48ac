// SPDX-License-Identifier: BSD-3-Clause
/// @file study.hpp
/// Studies: subcommands whose units (the plants of a random search, the cells of a sweep) run
/// independently, so a study can run whole, or as shard K of N (--shard K/N: the shard's
/// per-row CSV and a manifest), and `fel_sim merge` can put the shards together into the
/// files and the report of the whole run. The same Study object does both: merge rebuilds
/// it from the arguments stored in a manifest.
#pragma once

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "feedback_error_learning/config/studies/shard_set.hpp"
#include "subcommand.hpp"

namespace fel {
namespace sim {

class Study {
 public:
  virtual ~Study() = default;
  /// Units of the whole study (plants, grid cells).
  virtual size_t units() const = 0;
  /// Everything that decides the rows, as text (e.g. the resolved experiment of every run).
  /// With the study's options (optionsText) it makes the configuration hash of the manifests.
  virtual std::string configuration() const = 0;
  /// Before a run (not a merge): e.g. write the drawn plants. False: stop here (exit 0).
  virtual bool begin(bool sharded) { (void)sharded; return true; }
  /// Runs these units (0-based, ascending) on `threads` threads (<= 0: all cores) and
  /// returns their per-row CSV (header + one row per run, in the order of a whole run).
  virtual std::string run(const std::vector<size_t>& units, int threads, bool progress) const = 0;
  /// The whole study's per-row CSV from its shards' CSVs (sorted by shard), in the order a
  /// whole run writes it. @throws ConfigError naming the shard's CSV when it does not hold
  /// exactly the rows of its units.
  virtual std::string assemble(const std::vector<config::ShardPart>& parts) const = 0;
  /// Writes the result files for the whole study's per-row CSV under `out` (the subcommand's
  /// --out; may be empty) and returns the report to print. `merged`: called by merge.
  virtual std::string finish(const std::string& csv, const std::string& out, bool merged) const = 0;
  /// The timing line of a whole run.
  virtual std::string timing(const std::string& csv, double wall, int threads) const = 0;
};

/// The options every study subcommand has. The subcommand adds --out, --jobs and --quiet
/// (with its own help text) bound to these; the study machinery adds --shard and --check.
struct StudyCli {
  std::string out;
  int jobs = 0;
  bool quiet = false;
  std::string shard;
  bool check = false;  ///< --check: validate and describe the study, run nothing
};

using StudyFactory = std::function<std::unique_ptr<Study>()>;
/// Adds the subcommand's options to `app` (binding --out, --jobs, --quiet to `cli`) and
/// returns what builds the study from the parsed options (validating everything, so a bad
/// option is reported before anything runs).
using StudySetup = std::function<StudyFactory(CLI::App& app, StudyCli& cli)>;

/// Registers `name` as a subcommand that runs a study (whole or --shard K/N) and as a study
/// kind `fel_sim merge` can rebuild. `output_only`: options that change no result (besides
/// --out, --jobs, --quiet, --shard, --check, --help), left out of the configuration hash; every other
/// option, also one added later, is in it.
bool registerStudy(const std::string& name, StudySetup setup, std::set<std::string> output_only = {});

/// Adds --shard and --check (bound to `cli`): done for every study subcommand, and by merge
/// when it re-reads a study's arguments.
void addStudyOptions(CLI::App& app, StudyCli& cli);

/// What merge needs of a registered study kind.
struct StudyKind {
  std::string name;
  StudySetup setup;
  std::set<std::string> output_only;
};
/// @return nullptr when `name` is not a study.
const StudyKind* findStudy(const std::string& name);

/// The parsed options of `app` that can change a result, one "name=value" line each.
std::string optionsText(const CLI::App& app, const std::set<std::string>& output_only);
/// contentHash of optionsText and the study's configuration.
std::string configurationHash(const CLI::App& app, const StudyKind& kind, const Study& s);

/// The data rows of a per-row CSV (lines after the header, without newlines).
std::vector<std::string> csvDataLines(const std::string& csv);

}  // namespace sim
}  // namespace fel
