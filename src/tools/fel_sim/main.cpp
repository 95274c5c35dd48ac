// SPDX-License-Identifier: BSD-3-Clause
// fel_sim: the offline runner of feedback_error_learning (no roscore needed).
#include <iostream>
#include <map>

#include "feedback_error_learning/config/config_node.hpp"
#include "subcommand.hpp"

namespace fel {
namespace sim {
std::vector<Subcommand>& subcommands() {
  static std::vector<Subcommand> s;
  return s;
}
std::vector<std::string>& commandLine() {
  static std::vector<std::string> argv;
  return argv;
}
}  // namespace sim
}  // namespace fel

int main(int argc, char** argv) {
  using namespace fel::sim;
  commandLine().assign(argv, argv + argc);
  CLI::App app{"fel_sim: offline runner for feedback_error_learning experiments (no roscore)"};
  app.require_subcommand(1);
  std::map<std::string, Runner> runners;
  std::map<CLI::App*, std::string> names;
  for (auto& s : subcommands()) {
    CLI::App* sub = app.add_subcommand(s.name, "");
    runners[s.name] = s.setup(*sub);
    names[sub] = s.name;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitBadInput;
  }
  for (auto& kv : names) {
    if (kv.first->parsed()) {
      try {
        return runners[kv.second]();
      } catch (const fel::config::ConfigError& e) {
        std::cerr << "fel_sim " << kv.second << ": error: " << e.what() << "\n";
        return kExitBadInput;
      } catch (const fel::Error& e) {
        std::cerr << "fel_sim " << kv.second << ": error: " << e.what() << "\n";
        return kExitBadInput;
      } catch (const std::exception& e) {
        std::cerr << "fel_sim " << kv.second << ": error: " << e.what() << "\n";
        return kExitFailed;
      }
    }
  }
  return kExitBadInput;
}
