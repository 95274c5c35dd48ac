// SPDX-License-Identifier: BSD-3-Clause
/// @file shards.hpp
/// Splitting a study of independent units (plants of a random search, cells of a sweep) into N
/// shards by index: deterministic, balanced, each unit in exactly one shard.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace fel {
namespace study {

/// Shard K of N (1 <= K <= N).
struct Shard {
  int index = 1;
  int count = 1;
  bool operator==(const Shard& o) const { return index == o.index && count == o.count; }
};

/// Parses "K/N" with integers 1 <= K <= N. @throws Error naming "--shard" otherwise.
Shard parseShard(const std::string& text);

/// The units (0-based positions, ascending) of shard K/N among `units`: those with
/// position mod N = K - 1 (round robin). Shard sizes differ by at most one, and a trend of the
/// cost along the index (a sweep's rows, say) is spread over all shards. A shard may be empty
/// when N > units. @throws Error unless 1 <= K <= N.
std::vector<size_t> shardUnits(size_t units, const Shard& s);

/// The file stem of a shard, "shard-0003-of-0064" (zero-padded to at least 4 digits, so the
/// names sort in shard order).
std::string shardName(const Shard& s);

}  // namespace study
}  // namespace fel
