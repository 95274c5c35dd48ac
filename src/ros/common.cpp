// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/common.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>

namespace fel {
namespace graph {

const char* const kSections[] = {"simulation", "plant", "reference", "feedback_controller",
                                 "compensator", "recorder", "description", "thesis", "claim",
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

bool GraphOptions::has(const std::string& node) const {
  return std::find(nodes.begin(), nodes.end(), node) != nodes.end();
}

GraphOptions GraphOptions::parse(const config::ConfigNode& sim, const ros::NodeHandle& nh) {
  GraphOptions o;
  o.mode = sim.has("mode") ? sim["mode"].asEnum({"lockstep", "realtime"}) : "lockstep";
  const config::ConfigNode ls = sim.optional("lockstep");
  if (ls.defined()) {
    ls.allowKeys({"reference_window", "startup_timeout", "stall_warning"});
    o.reference_window = ls.get("reference_window", o.reference_window);
    if (o.reference_window < 1 || o.reference_window > 10000)
      ls["reference_window"].fail("must be in [1, 10000] steps");
    o.startup_timeout = ls.get("startup_timeout", o.startup_timeout);
    if (!(o.startup_timeout > 0)) ls["startup_timeout"].fail("must be > 0 [s]");
    o.stall_warning = ls.get("stall_warning", o.stall_warning);
    if (!(o.stall_warning > 0)) ls["stall_warning"].fail("must be > 0 [s]");
  }
  const config::ConfigNode rt = sim.optional("realtime");
  if (rt.defined()) {
    rt.allowKeys({"compensator_timeout", "reference_window"});
    o.compensator_timeout = rt.get("compensator_timeout", o.compensator_timeout);
    if (o.compensator_timeout < 1) rt["compensator_timeout"].fail("must be >= 1 [steps]");
    if (o.mode == "realtime") {
      o.reference_window = rt.get("reference_window", o.reference_window);
      if (o.reference_window < 1 || o.reference_window > 10000)
        rt["reference_window"].fail("must be in [1, 10000] steps");
    }
  }
  if (!nh.getParam("graph/nodes", o.nodes))
    o.nodes = {"plant", "reference", "feedback_controller", "compensator", "recorder"};
  return o;
}

namespace {
std::mutex& localMutex() {
  static std::mutex m;
  return m;
}
std::set<std::string>& localNodes() {
  static std::set<std::string> s;
  return s;
}
}  // namespace

void announceLocal(const std::string& full_name) {
  std::lock_guard<std::mutex> lock(localMutex());
  localNodes().insert(full_name);
}

bool isLocal(const std::string& full_name) {
  std::lock_guard<std::mutex> lock(localMutex());
  return localNodes().count(full_name) > 0;
}

std::string fullName(const std::string& ns, const std::string& name) {
  return (ns.empty() || ns.back() != '/') ? ns + "/" + name : ns + name;
}

ros::SubscriberStatusCallback PublishGate::track(const std::string& topic, const std::string& ns,
                                                 const std::vector<std::string>& nodes) {
  static const std::map<std::string, std::vector<std::string>> kConsumers = {
      {"plant/output", {"feedback_controller", "reference", "recorder"}},
      {"reference/output", {"compensator", "recorder"}},
      {"compensator/feedforward", {"feedback_controller", "recorder"}},
      {"feedback_controller/command", {"plant", "compensator", "recorder"}},
  };
  auto p = std::make_shared<Pub>();
  p->topic = topic;
  for (const auto& c : kConsumers.at(topic))
    if (std::find(nodes.begin(), nodes.end(), c) != nodes.end()) p->consumers.push_back(fullName(ns, c));
  {
    std::lock_guard<std::mutex> lock(m_);
    pubs_.push_back(p);
  }
  return [this, p](const ros::SingleSubscriberPublisher& s) {
    std::lock_guard<std::mutex> lock(m_);
    p->connected.insert(s.getSubscriberName());
  };
}

bool PublishGate::open() {
  std::lock_guard<std::mutex> lock(m_);
  if (open_) return true;
  const std::string self = ros::this_node::getName();
  for (const auto& p : pubs_)
    for (const auto& c : p->consumers)
      if (!(p->connected.count(c) || (isLocal(c) && p->connected.count(self)))) return false;
  open_ = true;
  return true;
}

std::string PublishGate::waiting() {
  std::lock_guard<std::mutex> lock(m_);
  const std::string self = ros::this_node::getName();
  std::string s;
  for (const auto& p : pubs_)
    for (const auto& c : p->consumers)
      if (!(p->connected.count(c) || (isLocal(c) && p->connected.count(self))))
        s += (s.empty() ? "" : "; ") + p->topic + ": waiting for " + c;
  return s.empty() ? "none" : s;
}

bool diverged(const Vec& e, const Vec& u, const Vec& y, double bound) {
  auto bad = [bound](const Vec& v) {
    return !v.allFinite() || (v.size() && v.cwiseAbs().maxCoeff() > bound);
  };
  return bad(e) || bad(u) || bad(y);
}

void checkPlainName(const std::string& name, const char* what) {
  if (name.empty()) throw std::runtime_error(std::string(what) + ": empty name");
  if (name.find('/') != std::string::npos || name.find("..") != std::string::npos)
    throw std::runtime_error(std::string(what) + " '" + name +
                             "': must be a plain file name (no '/' and no '..')");
}

void makeDirs(const std::string& dir) {
  std::string cur;
  for (size_t i = 0; i <= dir.size(); ++i) {
    if ((i == dir.size() || dir[i] == '/') && !cur.empty()) ::mkdir(cur.c_str(), 0755);
    if (i < dir.size()) cur += dir[i];
  }
  struct stat st;
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw std::runtime_error(dir + ": cannot create the directory");
}

std::string expandHome(const std::string& path) {
  if (path.rfind("~/", 0) == 0) {
    const char* home = std::getenv("HOME");
    return std::string(home ? home : "") + path.substr(1);
  }
  return path;
}

}  // namespace graph
}  // namespace fel
