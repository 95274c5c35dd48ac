// SPDX-License-Identifier: BSD-3-Clause
/// @file subcommand.hpp
/// fel_sim subcommands register themselves here: each file defines a setup function that adds
/// a CLI11 subcommand and returns the callback that runs it (returning the exit code).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace fel {
namespace sim {

/// Exit codes: 0 success, 1 the run failed (e.g. diverged when --fail-on-divergence),
/// 2 bad input (config error, bad arguments).
constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;

using Runner = std::function<int()>;
using Setup = std::function<Runner(CLI::App& app)>;

struct Subcommand {
  std::string name;
  Setup setup;
};

std::vector<Subcommand>& subcommands();
/// The whole command line (argv) of this fel_sim process, set by main.
std::vector<std::string>& commandLine();
inline bool registerSubcommand(const std::string& name, Setup s) {
  subcommands().push_back({name, std::move(s)});
  return true;
}

}  // namespace sim
}  // namespace fel
