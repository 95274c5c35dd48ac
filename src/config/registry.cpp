// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/registry.hpp"

#include <map>
#include <set>

namespace fel {
namespace config {

namespace {

template <typename F>
std::map<std::string, F>& registry() {
  static std::map<std::string, F> r;
  return r;
}

// Names registered more than once (by two blocks in different files): a lookup of such a name
// fails loudly instead of silently using whichever registration ran last.
template <typename F>
std::set<std::string>& duplicates() {
  static std::set<std::string> d;
  return d;
}

template <typename F>
bool add(const std::string& name, F f) {
  if (registry<F>().count(name)) duplicates<F>().insert(name);
  registry<F>()[name] = std::move(f);
  return true;
}

template <typename F>
std::vector<std::string> names() {
  std::vector<std::string> v;
  for (const auto& kv : registry<F>()) v.push_back(kv.first);
  return v;
}

template <typename F>
const F& lookup(const ConfigNode& type_node, const char* what) {
  const std::string t = type_node.asString();
  const auto& r = registry<F>();
  auto it = r.find(t);
  if (it == r.end())
    type_node.fail("unknown " + std::string(what) + " '" + t + "' (expected one of: " + joinNames(names<F>()) + ")");
  if (duplicates<F>().count(t))
    type_node.fail(std::string(what) + " '" + t + "' is registered by two different blocks (a name clash in the build)");
  return it->second;
}

}  // namespace

std::string joinNames(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

bool registerPlant(const std::string& type, PlantFactory f) { return add(type, std::move(f)); }
bool registerController(const std::string& type, ControllerFactory f) { return add(type, std::move(f)); }
bool registerReference(const std::string& type, ReferenceFactory f) { return add(type, std::move(f)); }
bool registerLaw(const std::string& id, LawFactory f) { return add(id, std::move(f)); }
std::vector<std::string> plantTypes() { return names<PlantFactory>(); }
std::vector<std::string> controllerTypes() { return names<ControllerFactory>(); }
std::vector<std::string> referenceTypes() { return names<ReferenceFactory>(); }
std::vector<std::string> lawIds() { return names<LawFactory>(); }

const PlantFactory& plantFactory(const ConfigNode& n) { return lookup<PlantFactory>(n, "plant type"); }
const ControllerFactory& controllerFactory(const ConfigNode& n) { return lookup<ControllerFactory>(n, "controller type"); }
const ReferenceFactory& referenceFactory(const ConfigNode& n) { return lookup<ReferenceFactory>(n, "reference type"); }
const LawFactory& lawFactory(const ConfigNode& n) { return lookup<LawFactory>(n, "law"); }

}  // namespace config
}  // namespace fel
