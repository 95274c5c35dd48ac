// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/rviz/field_path.hpp"

#include <cctype>
#include <stdexcept>

namespace fel {
namespace rviz_plugin {

std::string FieldPath::resolvedTopic(const std::string& ns) const {
  if (!topic.empty() && topic.front() == '/') return topic;
  std::string n = ns.empty() ? "/" : ns;
  if (n.front() != '/') n = "/" + n;
  if (n.back() != '/') n += "/";
  return n + topic;
}

std::string FieldPath::text() const {
  return topic + "/" + field + (index >= 0 ? "[" + std::to_string(index) + "]" : "");
}

FieldPath parseFieldPath(const std::string& path) {
  const auto bad = [&](const std::string& why) { return std::invalid_argument("field '" + path + "': " + why); };
  FieldPath f;
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos || slash == 0) throw bad("expected <topic>/<field>[<index>], e.g. feedback_controller/command/e[0]");
  f.topic = path.substr(0, slash);
  std::string last = path.substr(slash + 1);
  const auto br = last.find('[');
  if (br != std::string::npos) {
    if (last.back() != ']' || br + 2 > last.size() - 1) throw bad("an index is written [i]");
    const std::string idx = last.substr(br + 1, last.size() - br - 2);
    for (char c : idx)
      if (!std::isdigit(static_cast<unsigned char>(c))) throw bad("the index must be a whole number >= 0");
    f.index = std::stoi(idx);
    last = last.substr(0, br);
  }
  if (last.empty()) throw bad("empty field name");
  for (char c : last)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) throw bad("a field name has letters, digits and '_'");
  f.field = last;
  return f;
}

std::vector<FieldPath> parseFieldPaths(const std::string& list) {
  std::vector<FieldPath> out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) out.push_back(parseFieldPath(cur));
    cur.clear();
  };
  for (char c : list) {
    if (c == ',' || c == ';' || std::isspace(static_cast<unsigned char>(c))) flush();
    else cur += c;
  }
  flush();
  return out;
}

}  // namespace rviz_plugin
}  // namespace fel
