// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/io/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace fel {
namespace config {

void makeDirs(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec))
    throw std::runtime_error(dir + ": cannot create the directory" + (ec ? ": " + ec.message() : std::string()));
}

namespace {
// A fresh temporary file next to `path`, created exclusively and never through a symlink (a
// planted <path>.tmp.* link or a stale file is not written through: the next name is taken).
int openTemporary(const std::string& path, std::string& tmp) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  if (!parent.empty()) makeDirs(parent);
  static std::atomic<unsigned> counter{0};
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST && errno != ELOOP)
      throw std::runtime_error(path + ": cannot create the temporary file " + tmp + ": " + std::strerror(errno));
  }
  if (fd < 0) throw std::runtime_error(path + ": cannot create a temporary file next to it");
  return fd;
}

// All of [p, p + n) to fd; false with errno set on an error.
bool writeAll(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}

// fsync, close, rename tmp over path; removes tmp on failure. err: an earlier write's errno.
void finish(int fd, const std::string& tmp, const std::string& path, bool ok, int err) {
  ok = ok && ::fsync(fd) == 0;
  ok = (::close(fd) == 0) && ok;
  if (!ok) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": write failed" + (err ? std::string(": ") + std::strerror(err) : std::string()));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
}
}  // namespace

void writeFileAtomic(const std::string& path, const std::string& content) {
  std::string tmp;
  const int fd = openTemporary(path, tmp);
  const bool ok = writeAll(fd, content.data(), content.size());
  finish(fd, tmp, path, ok, ok ? 0 : errno);
}

StreamingFile::StreamingFile(const std::string& path) : path_(path) { fd_ = openTemporary(path, tmp_); }

StreamingFile::~StreamingFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void StreamingFile::write(const std::string& data) {
  if (fd_ < 0) throw std::runtime_error(path_ + ": already committed");
  if (!writeAll(fd_, data.data(), data.size()))
    throw std::runtime_error(path_ + ": write to " + tmp_ + " failed: " + std::strerror(errno));
}

void StreamingFile::commit() {
  if (fd_ < 0) throw std::runtime_error(path_ + ": already committed");
  const int fd = fd_;
  fd_ = -1;
  finish(fd, tmp_, path_, true, 0);
}

void checkPlainName(const std::string& name, const char* what) {
  if (name.empty()) throw std::runtime_error(std::string(what) + ": empty name");
  if (name.find('/') != std::string::npos || name.find("..") != std::string::npos)
    throw std::runtime_error(std::string(what) + " '" + name +
                             "': must be a plain file name (no '/' and no '..')");
}

std::string expandHome(const std::string& path) {
  if (path.rfind("~/", 0) == 0) {
    const char* home = std::getenv("HOME");
    return std::string(home ? home : "") + path.substr(1);
  }
  return path;
}

std::string rosHome() {
  const char* ros_home = std::getenv("ROS_HOME");
  if (ros_home && *ros_home) return ros_home;
  return expandHome("~/.ros");
}

}  // namespace config
}  // namespace fel
