// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/plants/measurement_noise.hpp"

#include <cmath>

namespace fel {

namespace {
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}
/// A uniform in (0, 1) from the top 53 bits (never 0: log() below stays finite).
double open01(std::uint64_t h) { return (static_cast<double>(h >> 11) + 0.5) * (1.0 / 9007199254740992.0); }
}  // namespace

void MeasurementNoiseParams::validate(int outputs) const {
  if (std.size() != outputs)
    throw Error("std", "has " + std::to_string(std.size()) + " entries, the plant has " +
                           std::to_string(outputs) + " outputs (give one number or one per output)");
  for (int j = 0; j < std.size(); ++j)
    if (!(std::isfinite(std(j)) && std(j) >= 0.0))
      throw Error("std", "entry " + std::to_string(j) + " must be finite and >= 0 (output units)");
}

double measurementNoiseSample(std::uint64_t seed, std::uint64_t k, std::uint64_t j) {
  const std::uint64_t h = splitmix64(splitmix64(splitmix64(seed) ^ k) ^ (j * 0xD1B54A32D192ED03ULL));
  const double u1 = open01(splitmix64(h)), u2 = open01(splitmix64(h ^ 0xA0761D6478BD642FULL));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

NoisyOutputPlant::NoisyOutputPlant(std::unique_ptr<Plant> inner, MeasurementNoiseParams p)
    : inner_(std::move(inner)), p_(std::move(p)) {
  require(inner_ != nullptr, "measurement noise: no plant");
  p_.validate(inner_->numOutputs());
  t_ = inner_->time();
}

NoisyOutputPlant::NoisyOutputPlant(const NoisyOutputPlant& o)
    : Plant(o), inner_(o.inner_->clone()), p_(o.p_), k_(o.k_) {}

void NoisyOutputPlant::outputInto(Vec& y) const {
  inner_->outputInto(y);
  for (int j = 0; j < y.size(); ++j)
    if (p_.std(j) > 0.0) y(j) += p_.std(j) * measurementNoiseSample(p_.seed, k_, static_cast<std::uint64_t>(j));
}

void NoisyOutputPlant::step(const Vec& u, double Ts) {
  inner_->step(u, Ts);
  ++k_;
  t_ = inner_->time();
}

void NoisyOutputPlant::reset() {
  inner_->reset();
  k_ = 0;
  t_ = inner_->time();
}

const Plant& withoutMeasurementNoise(const Plant& p) {
  const Plant* q = &p;
  while (const auto* n = dynamic_cast<const NoisyOutputPlant*>(q)) q = &n->inner();
  return *q;
}

}  // namespace fel
