// SPDX-License-Identifier: BSD-3-Clause
/// @file hot_path.hpp
/// Marks the adapters' per-step code for the allocation test (test/ros/test_allocation_nodes.cpp,
/// doc/testing.md "Allocation"): a HotPath scope at the entry of every per-step callback, a
/// RosCall scope around each call into roscpp (publish), whose own allocations (serialization
/// buffers, shared pointers of the transport) are not ours. The test's malloc counts only
/// allocations made while the calling thread is inside a HotPath scope and not inside a RosCall.
/// Costs one thread-local increment per scope; nothing else reads it.
#pragma once

namespace fel {
namespace graph {

/// > 0 while this thread runs our per-step code (read by the allocation test's malloc hook).
extern __thread int hot_path_depth;

class HotPath {
 public:
  HotPath() { ++hot_path_depth; }
  ~HotPath() { --hot_path_depth; }
  HotPath(const HotPath&) = delete;
  HotPath& operator=(const HotPath&) = delete;
};

/// Inside a HotPath: the code in this scope is roscpp's (a publish), not counted.
class RosCall {
 public:
  RosCall() : saved_(hot_path_depth) { hot_path_depth = 0; }
  ~RosCall() { hot_path_depth = saved_; }
  RosCall(const RosCall&) = delete;
  RosCall& operator=(const RosCall&) = delete;

 private:
  int saved_;
};

/// publisher.publish(message) outside the count.
template <class P, class M>
void publishUncounted(const P& publisher, const M& message) {
  RosCall r;
  publisher.publish(message);
}

}  // namespace graph
}  // namespace fel
