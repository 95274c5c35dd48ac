// SPDX-License-Identifier: BSD-3-Clause
/// @file message_pool.hpp
/// Reused outgoing messages: a node publishes a shared pointer from the pool instead of a new
/// message every step. roscpp keeps the pointer while it delivers it (a subscriber in this
/// process, e.g. a nodelet, even holds it in its own buffers), so a message is handed out again
/// only when the pool holds its last reference. Its vectors keep their capacity, so filling it
/// with the same sizes as last time allocates nothing. The pool grows (allocating) while more
/// messages are in flight than it has; warm() makes that many at start-up, with the capacity
/// of their vectors reserved, so a backlog of up to that many messages in the subscribers'
/// queues (realtime: a consumer behind the plant's clock) allocates nothing either.
#pragma once

#include <boost/make_shared.hpp>
#include <boost/shared_ptr.hpp>

#include <vector>

namespace fel {
namespace graph {

/// How many messages each node's pool makes before the run (MessagePool::warm): a backlog of
/// this many periods in a consumer's queue stays allocation-free (the reference adds its window).
constexpr size_t kWarmMessages = 64;

template <class M>
class MessagePool {
 public:
  explicit MessagePool(size_t reserve = 16) { slots_.reserve(reserve); }
  /// A message nobody else holds (its fields are those of its last use: overwrite them all).
  boost::shared_ptr<M> acquire() {
    const size_t n = slots_.size();
    for (size_t i = 0; i < n; ++i) {
      const size_t j = (next_ + i) % n;
      if (slots_[j].use_count() == 1) {
        next_ = (j + 1) % n;
        return slots_[j];
      }
    }
    slots_.push_back(boost::make_shared<M>());
    next_ = 0;
    return slots_.back();
  }
  /// Makes the pool hold at least `n` messages, each prepared by `prepare(M&)` (reserve the
  /// capacity of its vectors); before the run, off the per-step path.
  template <class F>
  void warm(size_t n, F prepare) {
    slots_.reserve(n);
    std::vector<boost::shared_ptr<M>> held;  // all held at once: acquire() makes new ones
    held.reserve(n);
    while (held.size() < n) {
      held.push_back(acquire());
      prepare(*held.back());
    }
  }
  size_t size() const { return slots_.size(); }

 private:
  std::vector<boost::shared_ptr<M>> slots_;
  size_t next_ = 0;
};

}  // namespace graph
}  // namespace fel
