// SPDX-License-Identifier: BSD-3-Clause
/// @file manifest.hpp
/// The manifest of one shard of a study (`fel_sim random-search|sweep --shard K/N`): a small
/// JSON file next to the shard's per-row CSV that says which study it belongs to (the command
/// and the hash of its resolved configuration), which shard it is and what it holds. It is
/// written after the CSV, both atomically, so its presence means the shard is complete.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "feedback_error_learning/core/studies/shards.hpp"

namespace fel {
namespace config {

/// The manifest's "format" field; its "version" is 1.
constexpr const char* kShardManifestFormat = "feedback_error_learning/shard";

struct ShardManifest {
  std::string study;              ///< the subcommand: "random-search" or "sweep"
  std::vector<std::string> args;  ///< its arguments as given (merge re-reads the study from them)
  std::string command;            ///< the whole command line, shell-quoted, for people
  std::string cwd;                ///< the working directory it ran in
  std::string configuration_hash; ///< contentHash of the study's resolved configuration
  study::Shard shard;
  size_t units = 0;               ///< units (plants, cells) of the whole study
  size_t rows = 0;                ///< data rows of this shard's CSV
  std::string csv;                ///< the CSV's file name, in the manifest's directory
  std::string csv_hash;           ///< contentHash of the CSV file
  double wall_seconds = 0.0;      ///< the shard's run time
  double cpu_seconds = -1.0;      ///< the CPU time (user + system) of its runs; < 0: not recorded
  int threads = 0;
  std::string host;
  std::string path;               ///< where it was read from (not written)
};

/// "fnv1a64:" + 16 hex digits of the 64-bit FNV-1a hash of `text` (a consistency check, not a
/// cryptographic one).
std::string contentHash(const std::string& text);

/// `args` joined with spaces, each quoted for a POSIX shell where needed.
std::string shellQuote(const std::vector<std::string>& args);

std::string manifestJson(const ShardManifest& m);
/// @throws ConfigError naming the file (and the field) when it cannot be read or is not a
/// version-1 shard manifest.
ShardManifest readManifest(const std::string& path);

}  // namespace config
}  // namespace fel
