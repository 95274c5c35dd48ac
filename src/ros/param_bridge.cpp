// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/param_bridge.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "feedback_error_learning/config/config_node.hpp"

namespace fel {
namespace graph {

const char* const kSections[] = {"simulation", "plant", "reference", "feedback_controller",
                                 "compensator", "recorder", "visualizer", "description", "thesis", "claim",
                                 nullptr};

namespace {

std::string doubleText(double d) {
  if (std::isnan(d)) return ".nan";
  if (std::isinf(d)) return d > 0 ? ".inf" : "-.inf";
  char buf[40];
  for (int prec = 15; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, d);
    if (std::strtod(buf, nullptr) == d) break;
  }
  std::string s(buf);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

YAML::Node xmlRpcToYaml(XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return YAML::Node(static_cast<bool>(v) ? "true" : "false");
    case XmlRpc::XmlRpcValue::TypeInt: return YAML::Node(std::to_string(static_cast<int>(v)));
    case XmlRpc::XmlRpcValue::TypeDouble: return YAML::Node(doubleText(static_cast<double>(v)));
    case XmlRpc::XmlRpcValue::TypeString: {
      YAML::Node n(static_cast<std::string>(v));
      n.SetTag("!");  // a quoted scalar: stays a string in summary.json
      return n;
    }
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node n(YAML::NodeType::Sequence);
      for (int i = 0; i < v.size(); ++i) n.push_back(xmlRpcToYaml(v[i]));
      return n;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node n(YAML::NodeType::Map);
      for (auto& kv : v) n[kv.first] = xmlRpcToYaml(kv.second);
      return n;
    }
    case XmlRpc::XmlRpcValue::TypeInvalid: return YAML::Node();
    default: throw std::runtime_error("unsupported parameter type (base64 or date-time)");
  }
}

YAML::Node readExperiment(const ros::NodeHandle& nh, const ros::NodeHandle& pnh,
                          const std::string& own, const std::vector<std::string>& sections) {
  YAML::Node root(YAML::NodeType::Map);
  for (const auto& s : sections) {
    const std::string name = s == own ? pnh.getNamespace() : nh.resolveName(s);
    XmlRpc::XmlRpcValue v;
    if (!ros::param::get(name, v)) continue;
    try {
      root[s] = xmlRpcToYaml(v);
    } catch (const std::exception& e) {
      throw config::ConfigError(s, e.what());
    }
  }
  return root;
}

void enterWorkingDirectory(const ros::NodeHandle& nh) {
  std::string dir;
  if (!nh.getParam("graph/working_directory", dir) || dir.empty()) return;
  if (::chdir(dir.c_str()) != 0)
    throw std::runtime_error("graph/working_directory: cannot change to '" + dir + "'");
}

}  // namespace graph
}  // namespace fel
