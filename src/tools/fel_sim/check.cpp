// SPDX-License-Identifier: BSD-3-Clause
// fel_sim check <experiment.yaml>
// Reads the file through the package's YAML reader, with its bounds (file size, nodes with the
// aliases expanded) and its syntax errors (line and column), and prints "FILE: ok" or the error
// (exit 2). experiment.launch runs it before roslaunch's own reader (which expands aliases
// without a bound) loads the file.
#include <cstdio>
#include <memory>

#include "feedback_error_learning/config/config_node.hpp"
#include "subcommand.hpp"

namespace fel {
namespace sim {
namespace {

const bool kRegistered = registerSubcommand("check", [](CLI::App& app) -> Runner {
  auto file = std::make_shared<std::string>();
  app.description("Check that a YAML file is within the reader's bounds (size, aliases) and parses");
  app.add_option("file", *file, "YAML file")->required();
  return [file] {
    config::loadYamlFile(*file);
    std::printf("%s: ok\n", file->c_str());
    return kExitOk;
  };
});

}  // namespace
}  // namespace sim
}  // namespace fel
