// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/master_watch.hpp"

#include <pthread.h>
#include <ros/connection_manager.h>
#include <ros/master.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <ros/xmlrpc_manager.h>
#include <xmlrpcpp/XmlRpc.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <utility>
#include <vector>

#include "feedback_error_learning/ros/realtime_setup.hpp"

namespace fel {
namespace graph {

namespace {

struct Snapshot {
  std::map<std::string, std::string> publications, subscriptions;  // topic -> type
  std::set<std::string> services;
  XmlRpc::XmlRpcValue params;  // the namespace's tree
  bool have_params = false;
  bool use_sim_time = false, have_use_sim_time = false;
};

// The master's answer [code, message, value]: value when code == 1.
bool call(const std::string& method, XmlRpc::XmlRpcValue args, XmlRpc::XmlRpcValue& value) {
  XmlRpc::XmlRpcValue result;
  return ros::master::execute(method, args, result, value, false);
}

XmlRpc::XmlRpcValue callerArgs() {
  XmlRpc::XmlRpcValue a;
  a[0] = ros::this_node::getName();
  return a;
}

// Topics (or services) of the system state's section whose node list holds this process.
template <typename F>
void forMine(XmlRpc::XmlRpcValue& section, F f) {
  const std::string me = ros::this_node::getName();
  if (section.getType() != XmlRpc::XmlRpcValue::TypeArray) return;
  for (int i = 0; i < section.size(); ++i) {
    XmlRpc::XmlRpcValue& entry = section[i];
    if (entry.getType() != XmlRpc::XmlRpcValue::TypeArray || entry.size() != 2) continue;
    XmlRpc::XmlRpcValue& nodes = entry[1];
    if (nodes.getType() != XmlRpc::XmlRpcValue::TypeArray) continue;
    for (int j = 0; j < nodes.size(); ++j)
      if (nodes[j].getType() == XmlRpc::XmlRpcValue::TypeString && static_cast<std::string>(nodes[j]) == me)
        f(static_cast<std::string>(entry[0]));
  }
}

bool takeSnapshot(Snapshot& s) {
  XmlRpc::XmlRpcValue state, types;
  if (!call("getSystemState", callerArgs(), state) || state.getType() != XmlRpc::XmlRpcValue::TypeArray ||
      state.size() != 3)
    return false;
  if (!call("getTopicTypes", callerArgs(), types) || types.getType() != XmlRpc::XmlRpcValue::TypeArray) return false;
  std::map<std::string, std::string> type_of;
  for (int i = 0; i < types.size(); ++i)
    if (types[i].getType() == XmlRpc::XmlRpcValue::TypeArray && types[i].size() == 2)
      type_of[static_cast<std::string>(types[i][0])] = static_cast<std::string>(types[i][1]);
  const auto type = [&type_of](const std::string& t) {
    const auto it = type_of.find(t);
    return it == type_of.end() ? std::string("*") : it->second;
  };
  Snapshot n;
  forMine(state[0], [&](const std::string& t) { n.publications[t] = type(t); });
  forMine(state[1], [&](const std::string& t) { n.subscriptions[t] = type(t); });
  forMine(state[2], [&](const std::string& srv) { n.services.insert(srv); });
  const std::string ns = ros::this_node::getNamespace();
  n.have_params = ros::param::get(ns, n.params);
  n.have_use_sim_time = ros::param::get("/use_sim_time", n.use_sim_time);
  s = std::move(n);
  return true;
}

// A call of this process's own slave API (the XML-RPC server roscpp runs on its own thread).
bool selfCall(const std::string& method, XmlRpc::XmlRpcValue& args, XmlRpc::XmlRpcValue& result) {
  XmlRpc::XmlRpcClient self(ros::network::getHost().c_str(),
                            static_cast<int>(ros::XMLRPCManager::instance()->getServerPort()), "/");
  const bool ok = self.execute(method.c_str(), args, result);
  self.close();
  return ok;
}

// The XML-RPC URIs of the publishers this process receives `topic` from (getBusInfo: for an
// inbound connection the destination is the publisher's URI).
std::vector<std::string> connectedPublishers(const std::string& topic) {
  std::vector<std::string> uris;
  XmlRpc::XmlRpcValue a, result;
  a[0] = ros::this_node::getName();
  if (!selfCall("getBusInfo", a, result) || result.getType() != XmlRpc::XmlRpcValue::TypeArray || result.size() != 3)
    return uris;
  XmlRpc::XmlRpcValue& info = result[2];
  if (info.getType() != XmlRpc::XmlRpcValue::TypeArray) return uris;
  for (int i = 0; i < info.size(); ++i) {
    XmlRpc::XmlRpcValue& c = info[i];
    if (c.getType() != XmlRpc::XmlRpcValue::TypeArray || c.size() < 5) continue;
    if (static_cast<std::string>(c[2]) == "i" && static_cast<std::string>(c[4]) == topic)
      uris.push_back(static_cast<std::string>(c[1]));
  }
  return uris;
}

// Registers everything in the snapshot again; returns a summary for the log.
std::string registerAgain(const Snapshot& s) {
  const std::string me = ros::this_node::getName();
  const std::string api = ros::XMLRPCManager::instance()->getServerURI();
  const std::string service_api =
      "rosrpc://" + ros::network::getHost() + ":" + std::to_string(ros::ConnectionManager::instance()->getTCPPort());
  int pubs = 0, subs = 0, srvs = 0, failed = 0;
  // The parameters first: a node that starts now (a respawned one) reads them.
  if (s.have_params) ros::param::set(ros::this_node::getNamespace(), s.params);
  if (s.have_use_sim_time) ros::param::set("/use_sim_time", s.use_sim_time);
  XmlRpc::XmlRpcValue value;
  // The master's register* calls all take (caller_id, name, type or service API, caller API).
  const auto registration = [&me, &api](const std::string& name, const std::string& second) {
    XmlRpc::XmlRpcValue a;
    a[0] = me;
    a[1] = name;
    a[2] = second;
    a[3] = api;
    return a;
  };
  for (const auto& kv : s.publications)
    call("registerPublisher", registration(kv.first, kv.second), value) ? ++pubs : ++failed;
  for (const auto& kv : s.subscriptions) {
    if (!call("registerSubscriber", registration(kv.first, kv.second), value)) {
      ++failed;
      continue;
    }
    ++subs;
    // The publishers the master knows now, with the ones this process is connected to (a
    // publisherUpdate drops every connection not in its list, and a publisher that has not
    // registered again yet is still in the loop): roscpp connects to the new ones only.
    XmlRpc::XmlRpcValue pubs_now = value;
    if (pubs_now.getType() != XmlRpc::XmlRpcValue::TypeArray) pubs_now.setSize(0);
    std::set<std::string> have;
    for (int i = 0; i < pubs_now.size(); ++i) have.insert(static_cast<std::string>(pubs_now[i]));
    for (const auto& uri : connectedPublishers(kv.first))
      if (have.insert(uri).second) pubs_now[pubs_now.size()] = uri;
    XmlRpc::XmlRpcValue u, result;
    u[0] = std::string("/master");
    u[1] = kv.first;
    u[2] = pubs_now;
    selfCall("publisherUpdate", u, result);
  }
  for (const auto& srv : s.services)
    call("registerService", registration(srv, service_api), value) ? ++srvs : ++failed;
  return std::to_string(pubs) + " publications, " + std::to_string(subs) + " subscriptions, " +
         std::to_string(srvs) + " services" + (s.have_params ? ", the parameters of " + ros::this_node::getNamespace() : "") +
         (failed ? " (" + std::to_string(failed) + " refused)" : "");
}

class Watch {
 public:
  explicit Watch(double period_s) : period_(period_s), thread_([this] { loop(); }) {}
  ~Watch() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void loop() {
    pthread_setname_np(pthread_self(), "fel_masterwatch");  // tests tell it from the loop's threads
    exemptThisThreadFromRealtime();
    int last_pid = 0;
    Snapshot snap;
    bool have = false;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(m_);
        if (cv_.wait_for(lock, std::chrono::duration<double>(period_), [this] { return stop_; })) return;
      }
      if (!ros::ok()) continue;
      XmlRpc::XmlRpcValue pid;
      if (!call("getPid", callerArgs(), pid) || pid.getType() != XmlRpc::XmlRpcValue::TypeInt) continue;
      const int p = static_cast<int>(pid);
      if (last_pid != 0 && p != last_pid && have) {
        ROS_WARN("%s: the master restarted (pid %d, was %d): registered again %s", ros::this_node::getName().c_str(), p,
                 last_pid, registerAgain(snap).c_str());
      }
      last_pid = p;
      Snapshot n;
      if (takeSnapshot(n)) {
        snap = std::move(n);
        have = true;
      }
    }
  }
  double period_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace

void MasterWatch::startOnce(double period_s) {
  static std::once_flag once;
  static std::unique_ptr<Watch> watch;
  std::call_once(once, [period_s] { watch = std::make_unique<Watch>(period_s); });
}

}  // namespace graph
}  // namespace fel
