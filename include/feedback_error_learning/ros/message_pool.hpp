// SPDX-License-Identifier: BSD-3-Clause
/// @file message_pool.hpp
/// Reused outgoing messages: a node publishes a shared pointer from the pool instead of a new
/// message every step. roscpp keeps the pointer while it delivers it (a subscriber in this
/// process, e.g. a nodelet, even holds it in its own buffers), so a message is handed out again
/// only when the pool holds its last reference. Its vectors keep their capacity, so filling it
/// with the same sizes as last time allocates nothing. The pool grows (allocating) while more
/// messages are in flight than it has, i.e. during the first steps.
#pragma once

#include <boost/make_shared.hpp>
#include <boost/shared_ptr.hpp>

#include <vector>

namespace fel {
namespace graph {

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
  size_t size() const { return slots_.size(); }

 private:
  std::vector<boost::shared_ptr<M>> slots_;
  size_t next_ = 0;
};

}  // namespace graph
}  // namespace fel
