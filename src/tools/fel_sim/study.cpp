// SPDX-License-Identifier: BSD-3-Clause
// Running a study whole or as one shard (--shard K/N), with its manifest.
#include "study.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <thread>

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/core/studies/shards.hpp"

namespace fel {
namespace sim {

namespace {

std::map<std::string, StudyKind>& kinds() {
  static std::map<std::string, StudyKind> k;
  return k;
}

/// The arguments after the subcommand's name in this process's command line.
std::vector<std::string> subcommandArgs(const std::string& name) {
  const auto& argv = commandLine();
  for (size_t i = 1; i < argv.size(); ++i)
    if (argv[i] == name) return std::vector<std::string>(argv.begin() + static_cast<long>(i) + 1, argv.end());
  return {};
}

/// User + system CPU time of this process so far [s].
double cpuSeconds() {
  rusage u{};
  if (::getrusage(RUSAGE_SELF, &u) != 0) return -1.0;
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string hostName() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

int runStudy(const StudyKind& kind, const CLI::App& app, const StudyCli& cli, const StudyFactory& factory) {
  std::unique_ptr<Study> study = factory();
  const bool sharded = !cli.shard.empty();
  study::Shard shard;
  if (sharded) {
    try {
      shard = study::parseShard(cli.shard);
    } catch (const Error& e) {
      throw config::ConfigError("--shard", e.detail());
    }
    if (cli.out.empty())
      throw config::ConfigError("--shard", "needs --out DIR: the directory the shard's CSV and manifest go to");
  }
  if (cli.check) {
    std::printf("%s: %zu units, configuration hash %s\n", kind.name.c_str(), study->units(),
                configurationHash(app, kind, *study).c_str());
    return kExitOk;
  }
  if (!study->begin(sharded)) return kExitOk;
  std::vector<size_t> units;
  if (sharded) {
    units = study::shardUnits(study->units(), shard);
  } else {
    for (size_t i = 0; i < study->units(); ++i) units.push_back(i);
  }
  const bool progress = !cli.quiet && ::isatty(STDERR_FILENO);
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = cpuSeconds();
  const std::string csv = study->run(units, cli.jobs, progress);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = cpu0 < 0.0 ? -1.0 : cpuSeconds() - cpu0;
  const int threads = cli.jobs > 0 ? cli.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  if (!sharded) {
    const std::string report = study->finish(csv, cli.out, false);
    if (!cli.quiet) std::printf("%s\n%s", study->timing(csv, wall, threads).c_str(), report.c_str());
    return kExitOk;
  }
  // The CSV first, then the manifest that vouches for it: both atomic, so a killed task leaves
  // no manifest, and merge (and submit.sh --resume) see the shard as missing.
  const std::string stem = study::shardName(shard);
  const std::string csv_path = (std::filesystem::path(cli.out) / (stem + ".csv")).string();
  const std::string manifest_path = (std::filesystem::path(cli.out) / (stem + ".json")).string();
  config::writeFileAtomic(csv_path, csv);
  config::ShardManifest m;
  m.study = kind.name;
  m.args = subcommandArgs(kind.name);
  std::vector<std::string> whole{"fel_sim", kind.name};
  whole.insert(whole.end(), m.args.begin(), m.args.end());
  m.command = config::shellQuote(whole);
  std::error_code ec;
  m.cwd = std::filesystem::current_path(ec).string();
  m.configuration_hash = configurationHash(app, kind, *study);
  m.shard = shard;
  m.units = study->units();
  m.rows = csvDataLines(csv).size();
  m.csv = stem + ".csv";
  m.csv_hash = config::contentHash(csv);
  m.wall_seconds = wall;
  m.cpu_seconds = cpu;
  m.threads = threads;
  m.host = hostName();
  config::writeFileAtomic(manifest_path, config::manifestJson(m));
  if (!cli.quiet)
    std::printf("%s shard %d/%d: %zu of %zu units, %zu rows in %.1f s wall (%.1f s CPU) -> %s\n",
                kind.name.c_str(), shard.index, shard.count, units.size(), m.units, m.rows, wall, cpu,
                manifest_path.c_str());
  return kExitOk;
}

}  // namespace

bool registerStudy(const std::string& name, StudySetup setup, std::set<std::string> output_only) {
  kinds()[name] = StudyKind{name, setup, output_only};
  return registerSubcommand(name, [name](CLI::App& app) -> Runner {
    const StudyKind& kind = kinds().at(name);
    auto cli = std::make_shared<StudyCli>();
    StudyFactory factory = kind.setup(app, *cli);
    addStudyOptions(app, *cli);
    return [&kind, &app, cli, factory] { return runStudy(kind, app, *cli, factory); };
  });
}

void addStudyOptions(CLI::App& app, StudyCli& cli) {
  app.add_option("--shard", cli.shard,
                 "run only shard K of N (K/N): units i with i mod N = K - 1; writes "
                 "<out>/shard-K-of-N.csv and .json for `fel_sim merge` (--out is then a directory)");
  app.add_flag("--check", cli.check,
               "validate the options and inputs, print the number of units (plants, cells) and the "
               "configuration hash, run nothing");
}

const StudyKind* findStudy(const std::string& name) {
  auto it = kinds().find(name);
  return it == kinds().end() ? nullptr : &it->second;
}

std::string optionsText(const CLI::App& app, const std::set<std::string>& output_only) {
  static const std::set<std::string> always{"--help", "--out", "--jobs", "--quiet", "--shard", "--check"};
  std::string text;
  for (const CLI::Option* o : app.get_options()) {
    const std::string name = o->get_name(true);
    if (o->count() == 0 || always.count(o->get_name()) || output_only.count(o->get_name())) continue;
    text += (name.empty() ? o->get_name() : name) + "=";
    for (const auto& r : o->results()) text += r + "\x1f";
    text += "\n";
  }
  return text;
}

std::string configurationHash(const CLI::App& app, const StudyKind& kind, const Study& s) {
  return config::contentHash("study " + kind.name + "\n" + optionsText(app, kind.output_only) + "--\n" +
                             s.configuration());
}

std::vector<std::string> csvDataLines(const std::string& csv) {
  std::vector<std::string> out;
  std::istringstream in(csv);
  std::string l;
  bool header = true;
  while (std::getline(in, l)) {
    if (l.empty()) continue;
    if (header) {
      header = false;
      continue;
    }
    out.push_back(l);
  }
  return out;
}

}  // namespace sim
}  // namespace fel
