// SPDX-License-Identifier: BSD-3-Clause
/// @file step_buffer.hpp
/// Received messages waiting for their step, in a ring of slots indexed by step modulo the
/// capacity: putting, finding and dropping one allocates nothing (a std::map allocated a node
/// per message). The capacity must exceed the span of steps held at once (the nodes hold at
/// most simulation.*.reference_window + 2 steps; they size it with room to spare). A step that
/// lands on a slot held by another step replaces it (the newer message wins).
#pragma once

#include <algorithm>
#include <vector>

namespace fel {
namespace graph {

template <class T>  // T: a ConstPtr (empty means "no message")
class StepBuffer {
 public:
  explicit StepBuffer(size_t capacity = 1) : slots_(std::max<size_t>(capacity, 1)) {}
  void reset(size_t capacity) {
    slots_.assign(std::max<size_t>(capacity, 1), Slot());
    count_ = 0;
  }
  void put(unsigned long long step, const T& v) {
    Slot& s = slot(step);
    if (!s.v) ++count_;
    s.step = step;
    s.v = v;
    if (count_ == 1 || step < low_) low_ = step;
  }
  /// The message of `step`, or an empty pointer.
  const T* find(unsigned long long step) const {
    const Slot& s = slots_[step % slots_.size()];
    return s.v && s.step == step ? &s.v : nullptr;
  }
  bool has(unsigned long long step) const { return find(step) != nullptr; }
  bool empty() const { return count_ == 0; }
  void erase(unsigned long long step) {
    Slot& s = slot(step);
    if (s.v && s.step == step) drop(s);
  }
  /// Drops every step < `end`.
  void eraseBelow(unsigned long long end) {
    if (count_ == 0 || end <= low_) return;
    const unsigned long long span = std::min<unsigned long long>(end - low_, slots_.size());
    for (unsigned long long i = 0; i < span; ++i) {
      Slot& s = slots_[(low_ + i) % slots_.size()];
      if (s.v && s.step < end) drop(s);
    }
    if (end - low_ >= slots_.size())  // slots behind the scanned span
      for (Slot& s : slots_)
        if (s.v && s.step < end) drop(s);
    low_ = end;
  }
  void clear() { eraseBelow(~0ULL); }
  /// Drops every step >= `begin` (scans every slot: for rare events).
  void eraseFrom(unsigned long long begin) {
    for (Slot& s : slots_)
      if (s.v && s.step >= begin) drop(s);
  }
  /// The lowest step held (false when empty).
  bool lowest(unsigned long long& step) const {
    if (count_ == 0) return false;
    for (unsigned long long i = 0; i < slots_.size(); ++i) {
      const Slot& s = slots_[(low_ + i) % slots_.size()];
      if (s.v && s.step >= low_ && s.step < low_ + slots_.size()) {
        step = s.step;
        return true;
      }
    }
    step = ~0ULL;  // not in the window above low_: scan all
    for (const Slot& s : slots_)
      if (s.v) step = std::min(step, s.step);
    return true;
  }
  /// The highest step <= `step` held (false when there is none).
  bool atOrBefore(unsigned long long step, unsigned long long& found) const {
    if (count_ == 0) return false;
    for (unsigned long long i = 0; i < slots_.size() && i <= step; ++i) {
      const unsigned long long k = step - i;
      if (k < low_) break;
      if (has(k)) {
        found = k;
        return true;
      }
    }
    return false;
  }

 private:
  struct Slot {
    unsigned long long step = 0;
    T v;
  };
  Slot& slot(unsigned long long step) { return slots_[step % slots_.size()]; }
  void drop(Slot& s) {
    s.v = T();
    --count_;
  }
  std::vector<Slot> slots_;
  size_t count_ = 0;
  unsigned long long low_ = 0;  // no step below it is held
};

}  // namespace graph
}  // namespace fel
