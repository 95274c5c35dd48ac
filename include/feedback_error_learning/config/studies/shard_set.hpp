// SPDX-License-Identifier: BSD-3-Clause
/// @file shard_set.hpp
/// The shards of one study gathered for `fel_sim merge`, and the checks that they belong to one
/// study and cover it exactly once.
#pragma once

#include <string>
#include <vector>

#include "feedback_error_learning/config/studies/manifest.hpp"

namespace fel {
namespace config {

/// One shard of a study ready to merge: its manifest and its CSV text.
struct ShardPart {
  ShardManifest manifest;
  std::string csv_path;
  std::string csv;
};

/// The manifests `shard-*.json` in each directory of `paths` (or the manifest files given),
/// checked to be one study covered exactly once: the same study, configuration hash, shard
/// count and unit count (else the odd one out is a foreign shard), no shard twice, none
/// missing, and every CSV present with the hash and row count of its manifest. Sorted by shard.
/// @throws ConfigError naming the offending shard (its file, or the missing K/N).
std::vector<ShardPart> collectShards(const std::vector<std::string>& paths);

}  // namespace config
}  // namespace fel
