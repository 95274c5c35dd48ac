// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/studies/shard_set.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "feedback_error_learning/config/config_node.hpp"

namespace fel {
namespace config {

namespace {

namespace fs = std::filesystem;

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "cannot open the shard's CSV (its manifest names it)");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

size_t dataRows(const std::string& csv) {
  size_t lines = 0;
  std::istringstream in(csv);
  std::string l;
  while (std::getline(in, l))
    if (!l.empty()) ++lines;
  return lines > 0 ? lines - 1 : 0;  // without the header
}

std::string describe(const ShardManifest& m) {
  return m.study + " " + m.configuration_hash + ", " + std::to_string(m.shard.count) + " shards of " +
         std::to_string(m.units) + " units";
}

/// The key under which shards belong to one study.
std::string studyKey(const ShardManifest& m) { return describe(m); }

}  // namespace

std::vector<ShardPart> collectShards(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const auto& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(p, ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind("shard-", 0) == 0 && e.path().extension() == ".json") found.push_back(e.path().string());
      }
      if (found.empty()) throw ConfigError(p, "no shard manifests (shard-*.json) in this directory");
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(p, ec)) {
      files.push_back(p);
    } else {
      throw ConfigError(p, "no such directory or manifest file");
    }
  }
  if (files.empty()) throw ConfigError("merge", "no shard directories given");
  std::vector<ShardManifest> ms;
  for (const auto& f : files) ms.push_back(readManifest(f));

  // One study: the largest group of equal keys (ties: the group of the first file).
  std::map<std::string, size_t> count;
  for (const auto& m : ms) ++count[studyKey(m)];
  std::string ref = studyKey(ms.front());
  for (const auto& m : ms)
    if (count[studyKey(m)] > count[ref]) ref = studyKey(m);
  const ShardManifest* ref_m = nullptr;
  for (const auto& m : ms)
    if (studyKey(m) == ref && !ref_m) ref_m = &m;
  for (const auto& m : ms)
    if (studyKey(m) != ref)
      throw ConfigError(m.path, "foreign shard: it belongs to another study (" + describe(m) + ") than " +
                                    ref_m->path + " (" + describe(*ref_m) + ")");

  const int n = ref_m->shard.count;
  std::vector<const ShardManifest*> by_index(static_cast<size_t>(n) + 1, nullptr);
  for (const auto& m : ms) {
    auto& slot = by_index[static_cast<size_t>(m.shard.index)];
    if (slot)
      throw ConfigError(m.path, "duplicate shard: shard " + std::to_string(m.shard.index) + "/" +
                                    std::to_string(n) + " is also " + slot->path);
    slot = &m;
  }
  std::string missing;
  for (int k = 1; k <= n; ++k)
    if (!by_index[static_cast<size_t>(k)])
      missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(n) + " (" +
                 study::shardName({k, n}) + ".json)";
  if (!missing.empty()) {
    const std::string dir = fs::path(ref_m->path).parent_path().string();
    throw ConfigError(dir.empty() ? "." : dir,
                      "missing shard" + std::string(missing.find(',') == std::string::npos ? " " : "s ") +
                          missing + "; run them again (scripts/slurm/submit.sh --resume STUDY_DIR redoes only these)");
  }

  std::vector<ShardPart> parts;
  for (int k = 1; k <= n; ++k) {
    const ShardManifest& m = *by_index[static_cast<size_t>(k)];
    ShardPart p;
    p.manifest = m;
    p.csv_path = (fs::path(m.path).parent_path() / m.csv).string();
    p.csv = readText(p.csv_path);
    if (contentHash(p.csv) != m.csv_hash)
      throw ConfigError(p.csv_path, "does not match its manifest " + m.path + " (content hash " +
                                        contentHash(p.csv) + ", the manifest says " + m.csv_hash + ")");
    if (dataRows(p.csv) != m.rows)
      throw ConfigError(p.csv_path, std::to_string(dataRows(p.csv)) + " rows, its manifest says " +
                                        std::to_string(m.rows));
    parts.push_back(std::move(p));
  }
  return parts;
}

}  // namespace config
}  // namespace fel
