// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/reconfigure_server.hpp"

#include <dynamic_reconfigure/ConfigDescription.h>

#include <cmath>
#include <limits>

namespace fel {
namespace graph {

namespace dr = dynamic_reconfigure;

namespace {
const char* typeName(ReconfigureServer::Param::Type t) {
  switch (t) {
    case ReconfigureServer::Param::Type::kInt: return "int";
    case ReconfigureServer::Param::Type::kBool: return "bool";
    case ReconfigureServer::Param::Type::kDouble: break;
  }
  return "double";
}

void add(dr::Config& c, const ReconfigureServer::Param& p, double v) {
  switch (p.type) {
    case ReconfigureServer::Param::Type::kBool: {
      dr::BoolParameter b;
      b.name = p.name;
      b.value = v != 0.0;
      c.bools.push_back(b);
      break;
    }
    case ReconfigureServer::Param::Type::kInt: {
      dr::IntParameter i;
      i.name = p.name;
      const double lim = static_cast<double>(std::numeric_limits<int>::max());
      i.value = static_cast<int>(std::max(-lim, std::min(lim, v)));
      c.ints.push_back(i);
      break;
    }
    case ReconfigureServer::Param::Type::kDouble: {
      dr::DoubleParameter d;
      d.name = p.name;
      d.value = v;
      c.doubles.push_back(d);
      break;
    }
  }
}

void addStatus(dr::Config& c, const std::string& s) {
  dr::StrParameter p;
  p.name = "status";
  p.value = s;
  c.strs.push_back(p);
}

void addGroup(dr::Config& c) {
  dr::GroupState g;
  g.name = "Default";
  g.state = true;
  g.id = 0;
  g.parent = 0;
  c.groups.push_back(g);
}
}  // namespace

ReconfigureServer::Param ReconfigureServer::Param::gain(const TunableGain& g) {
  Param p;
  p.name = g.name;
  p.type = g.range.integer ? Type::kInt : Type::kDouble;
  p.value = g.value;
  p.range = g.range;
  p.description = g.description + " " + g.range.text();
  return p;
}

ReconfigureServer::ReconfigureServer(ros::NodeHandle nh, Handler handler) : nh_(nh), handler_(std::move(handler)) {
  descr_pub_ = nh_.advertise<dr::ConfigDescription>("parameter_descriptions", 1, true);
  update_pub_ = nh_.advertise<dr::Config>("parameter_updates", 1, true);
  srv_ = nh_.advertiseService("set_parameters", &ReconfigureServer::onSet, this);
}

dr::Config ReconfigureServer::values(const std::vector<Param>& ps, const std::string& status) const {
  dr::Config c;
  for (const auto& p : ps) add(c, p, p.value);
  addStatus(c, status);
  addGroup(c);
  return c;
}

void ReconfigureServer::publish(const std::vector<Param>& ps, const std::string& status) {
  std::lock_guard<std::mutex> lock(m_);
  status_ = status;
  std::vector<std::string> names;
  for (const auto& p : ps) names.push_back(p.name);
  if (names != described_ || described_.empty()) {
    dr::ConfigDescription d;
    dr::Group g;
    g.name = "Default";
    g.type = "";
    g.id = 0;
    g.parent = 0;
    for (const auto& p : ps) {
      dr::ParamDescription pd;
      pd.name = p.name;
      pd.type = typeName(p.type);
      pd.level = 0;
      pd.description = p.description;
      g.parameters.push_back(pd);
      add(d.min, p, p.type == Param::Type::kBool ? 0.0 : p.range.lo);
      add(d.max, p, p.type == Param::Type::kBool ? 1.0 : p.range.hi);
      add(d.dflt, p, p.value);
    }
    dr::ParamDescription st;
    st.name = "status";
    st.type = "str";
    st.description = "read only: what the last change did, from which step, or why it was refused";
    g.parameters.push_back(st);
    addStatus(d.min, "");
    addStatus(d.max, "");
    addStatus(d.dflt, "");
    addGroup(d.min);
    addGroup(d.max);
    addGroup(d.dflt);
    d.groups.push_back(g);
    descr_pub_.publish(d);
    described_ = names;
  }
  update_pub_.publish(values(ps, status_));
}

bool ReconfigureServer::onSet(dr::Reconfigure::Request& req, dr::Reconfigure::Response& res) {
  std::map<std::string, double> changes;
  for (const auto& b : req.config.bools) changes[b.name] = b.value ? 1.0 : 0.0;
  for (const auto& i : req.config.ints) changes[i.name] = static_cast<double>(i.value);
  for (const auto& d : req.config.doubles) changes[d.name] = d.value;
  const auto r = handler_(changes);
  publish(r.second, r.first);
  res.config = values(r.second, r.first);
  return true;
}

}  // namespace graph
}  // namespace fel
