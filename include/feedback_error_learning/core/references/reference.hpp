// SPDX-License-Identifier: BSD-3-Clause
/// @file reference.hpp
/// The reference interface: one channel r(t) with its derivatives (analytic where they exist),
/// and the vector reference of all channels. The signals are one file each in this folder.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/types.hpp"

namespace fel {

/// One sample of a (vector) reference.
struct ReferenceSample {
  Vec r, r_dot, r_ddot;
};

/// A scalar reference channel r(t).
class ReferenceChannel {
 public:
  virtual ~ReferenceChannel() = default;
  virtual std::string type() const = 0;
  /// r, r', r'' at time t [s]. Discontinuous signals (step, square) give 0 derivatives.
  virtual void sample(double t, double& r, double& r_dot, double& r_ddot) const = 0;
  /// r at time t alone, the same number as sample()'s r (for loops whose laws read no rates;
  /// the default calls sample()).
  virtual double value(double t) const;
  /// Peak |r|, |r'|, |r''| (used e.g. to normalise NN inputs); 0 when unknown.
  virtual void peaks(double& r, double& r_dot, double& r_ddot) const;
  /// The first time > t at which r jumps (+infinity for a continuous signal, the default). The
  /// continuous-time integrator stops there and restarts with the new value, so that no solver
  /// step straddles a jump; sample() at a jump time gives the value after the jump.
  virtual double nextBreak(double t) const;
  virtual std::unique_ptr<ReferenceChannel> clone() const = 0;
};

/// A vector reference: one channel per output.
class Reference {
 public:
  Reference() = default;
  explicit Reference(std::vector<std::unique_ptr<ReferenceChannel>> channels);
  Reference(const Reference& o);
  Reference& operator=(const Reference& o);
  Reference(Reference&&) = default;
  Reference& operator=(Reference&&) = default;

  int size() const { return static_cast<int>(channels_.size()); }
  ReferenceSample sample(double t) const;
  /// In-place sample (no allocation once `s` is sized).
  void sampleInto(double t, ReferenceSample& s) const;
  /// With rates = false only r is sampled (r_dot and r_ddot are left empty): the engine's form
  /// when no configured law reads them (Compensator::usesReferenceRates).
  /// Inline for rates = false with the sizes already right (every step of the engine).
  void sampleInto(double t, ReferenceSample& s, bool rates) const {
    const int m = size();
    if (rates || s.r.size() != m || s.r_dot.size() != 0 || s.r_ddot.size() != 0) {
      sampleSlow(t, s, rates);
      return;
    }
    double* r = s.r.data();
    for (int i = 0; i < m; ++i) r[i] = channels_[static_cast<size_t>(i)]->value(t);
  }
  const ReferenceChannel& channel(int i) const { return *channels_.at(static_cast<size_t>(i)); }
  /// The earliest nextBreak(t) of the channels.
  double nextBreak(double t) const;

 private:
  /// sampleInto() in general (sizing s, the rates).
  void sampleSlow(double t, ReferenceSample& s, bool rates) const;
  std::vector<std::unique_ptr<ReferenceChannel>> channels_;
};

}  // namespace fel
