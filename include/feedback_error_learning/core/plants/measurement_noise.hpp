// SPDX-License-Identifier: BSD-3-Clause
/// @file measurement_noise.hpp
/// Sensor noise on the plant output: y_k = h(x_k) + n_k, n_k,j ~ N(0, std_j^2), white, drawn
/// from a counter-based generator of (seed, k, j). The sample of step k depends on nothing but
/// the seed, the step count and the channel: output() may be called any number of times within
/// a step (the ROS plant node re-reads y for a late command) and gives the same value, a clone
/// or a reset repeats the sequence, and the ROS graph (lockstep) and fel_sim see the same noisy
/// y because both read the plant through the same object (config::makePlant wraps it).
///
/// Only y is noisy: outputRate() (the exact y' some plants give derivative feedback) and the
/// state stay the true ones, so a trace's x columns give the true output.
#pragma once

#include <cstdint>
#include <memory>

#include "feedback_error_learning/core/plants/plant.hpp"

namespace fel {

struct MeasurementNoiseParams {
  Vec std;                 ///< standard deviation per output channel (output units), >= 0
  std::uint64_t seed = 1;  ///< seed of the sequence
  /// @throws Error("std", ...) when a value is negative or not finite, or the size is not
  ///         `outputs`.
  void validate(int outputs) const;
};

/// The standard normal sample of (seed, step k, channel j): splitmix64 of the three, two
/// uniforms in (0, 1), Box-Muller. Stateless; the same arguments give the same value.
double measurementNoiseSample(std::uint64_t seed, std::uint64_t k, std::uint64_t j);

/// A plant whose output carries measurement noise; everything else is the inner plant's.
class NoisyOutputPlant : public Plant {
 public:
  NoisyOutputPlant(std::unique_ptr<Plant> inner, MeasurementNoiseParams p);
  NoisyOutputPlant(const NoisyOutputPlant& o);

  std::string type() const override { return inner_->type(); }
  int numInputs() const override { return inner_->numInputs(); }
  int numOutputs() const override { return inner_->numOutputs(); }
  int numStates() const override { return inner_->numStates(); }
  /// h(x_k) + n_k (k = steps since the last reset).
  void outputInto(Vec& y) const override;
  /// The inner plant's exact rate (no noise).
  void outputRateInto(Vec& y_dot) const override { inner_->outputRateInto(y_dot); }
  const Vec& state() const override { return inner_->state(); }
  void step(const Vec& u, double Ts) override;
  void reset() override;
  void setParameter(const std::string& name, double value) override { inner_->setParameter(name, value); }
  double parameter(const std::string& name) const override { return inner_->parameter(name); }
  std::vector<std::string> parameterNames() const override { return inner_->parameterNames(); }
  std::vector<Channel> outputChannels() const override { return inner_->outputChannels(); }
  std::vector<Channel> inputChannels() const override { return inner_->inputChannels(); }
  std::vector<Channel> stateChannels() const override { return inner_->stateChannels(); }
  /// No continuous form: the noise is a sampled signal (simulation.integrator: continuous
  /// refuses a noisy plant).
  bool hasContinuousForm() const override { return false; }
  std::unique_ptr<Plant> clone() const override { return std::make_unique<NoisyOutputPlant>(*this); }

  const Plant& inner() const { return *inner_; }
  const MeasurementNoiseParams& params() const { return p_; }
  /// Steps since the last reset (the k of n_k).
  std::uint64_t steps() const { return k_; }

 private:
  std::unique_ptr<Plant> inner_;
  MeasurementNoiseParams p_;
  std::uint64_t k_ = 0;
};

/// The plant under any NoisyOutputPlant wrappers (for code that needs the concrete model).
const Plant& withoutMeasurementNoise(const Plant& p);

}  // namespace fel
