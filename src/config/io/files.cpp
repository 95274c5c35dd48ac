// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/io/files.hpp"

#include <cstdio>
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

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  const std::string parent = std::filesystem::path(path).parent_path().string();
  if (!parent.empty()) makeDirs(parent);
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(path + ": cannot open for writing");
    f << content;
    f.flush();
    if (!f) throw std::runtime_error(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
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
