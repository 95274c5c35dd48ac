// SPDX-License-Identifier: BSD-3-Clause
/// @file files.hpp
/// File-system rules every output follows: atomic writes, one directory-creation helper, plain
/// names for files that a request or parameter names, "~/" expansion.
#pragma once

#include <string>

namespace fel {
namespace config {

/// Writes `content` to `path` atomically (a temporary file in the same directory, created with
/// O_EXCL | O_NOFOLLOW so that nothing is written through a planted link, fsync'ed, then
/// renamed over `path`), creating missing parent directories. @throws std::runtime_error naming
/// the path.
void writeFileAtomic(const std::string& path, const std::string& content);

/// A file written as it goes and put in place at the end: the content goes to a temporary file
/// next to `path` (created as writeFileAtomic's, O_EXCL | O_NOFOLLOW), commit() fsyncs it and
/// renames it over `path`. Destroyed without commit() (an error), the temporary file is removed;
/// a process killed before commit() leaves it as `<path>.tmp.<pid>.<n>` with what was written.
class StreamingFile {
 public:
  /// Creates the temporary file (and missing parent directories). @throws std::runtime_error.
  explicit StreamingFile(const std::string& path);
  ~StreamingFile();
  StreamingFile(const StreamingFile&) = delete;
  StreamingFile& operator=(const StreamingFile&) = delete;
  /// Appends `data`. @throws std::runtime_error naming the path.
  void write(const std::string& data);
  /// fsync, close, rename over the path. @throws std::runtime_error naming the path.
  void commit();
  const std::string& path() const { return path_; }
  const std::string& temporaryPath() const { return tmp_; }

 private:
  std::string path_, tmp_;
  int fd_ = -1;
};

/// mkdir -p. @throws std::runtime_error naming the directory.
void makeDirs(const std::string& dir);

/// A checked plain file name: not empty, no '/', no "..". @throws std::runtime_error naming
/// `what` otherwise.
void checkPlainName(const std::string& name, const char* what);

/// `path` with a leading "~/" expanded to $HOME.
std::string expandHome(const std::string& path);

/// Where ROS keeps its per-user files: $ROS_HOME when set and not empty, else $HOME/.ros (the
/// rule of roslaunch and rosbag). Default root of the recorder's outputs and of parameter files.
std::string rosHome();

}  // namespace config
}  // namespace fel
