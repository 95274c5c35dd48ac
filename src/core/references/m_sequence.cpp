// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/references/m_sequence.hpp"

#include <algorithm>
#include <cmath>

namespace fel {

namespace {
bool finite(double v) { return std::isfinite(v); }
}  // namespace

void MSequenceReference::Params::validate() const {
  require(bits >= 2 && bits <= 24, "reference.bits: must be in [2, 24] (period 2^bits - 1)");
  require(taps >= 1 && taps < bits, "reference.taps: must be in [1, bits - 1]");
  require(finite(hold) && hold > 0.0, "reference.hold: must be > 0 [s]");
  require(finite(amplitude), "reference.amplitude: must be finite");
  require(finite(offset), "reference.offset: must be finite");
  require(seed < (1u << bits), "reference.seed: must be in [1, 2^bits - 1] (0 = default)");
}

std::vector<std::uint8_t> MSequenceReference::generate(int p, int q, std::uint32_t seed, std::size_t n) {
  // Window w = x_{j+1} ... x_{j+p}, x_{j+1} in bit p-1; the next bit is
  // x_{j+p+1} = x_{j+1} XOR x_{j+p+1-q}, the latter in bit q-1.
  const std::uint32_t mask = (p == 32) ? 0xffffffffu : ((1u << p) - 1u);
  std::uint32_t w = seed & mask;
  std::vector<std::uint8_t> out(n);
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t first = (w >> (p - 1)) & 1u;
    out[j] = static_cast<std::uint8_t>(first);
    const std::uint32_t next = (first ^ (w >> (q - 1))) & 1u;
    w = ((w << 1) | next) & mask;
  }
  return out;
}

int MSequenceReference::defaultTaps(int p) {
  switch (p) {
    case 2: return 1;
    case 3: return 1;
    case 4: return 1;
    case 5: return 2;
    case 6: return 1;
    case 7: return 1;
    case 9: return 4;
    case 10: return 3;
    case 11: return 2;
    case 15: return 1;
    case 17: return 3;
    case 18: return 7;
    case 20: return 3;
    default:
      throw Error("reference.taps: no default for bits = " + std::to_string(p) +
                  " (defaults exist for 2-7, 9, 10, 11, 15, 17, 18, 20); give taps explicitly");
  }
}

MSequenceReference::MSequenceReference(Params p) : p_(p) {
  p_.validate();
  if (p_.seed == 0) p_.seed = 1u << (p_.bits - 1);
  const std::size_t N = (std::size_t{1} << p_.bits) - 1;
  // The recurrence is invertible, so the window sequence is purely periodic: the period is the
  // first return of the window to the seed. Full period <=> it returns first after N steps.
  const std::uint32_t mask = (1u << p_.bits) - 1u;
  std::uint32_t w = p_.seed;
  bits_.resize(N);
  for (std::size_t j = 0; j < N; ++j) {
    const std::uint32_t first = (w >> (p_.bits - 1)) & 1u;
    bits_[j] = static_cast<std::uint8_t>(first);
    w = ((w << 1) | ((first ^ (w >> (p_.taps - 1))) & 1u)) & mask;
    if (w == p_.seed && j + 1 < N)
      throw Error("reference.taps: x^" + std::to_string(p_.bits) + " + x^" + std::to_string(p_.taps) +
                  " + 1 is not primitive (period " + std::to_string(j + 1) + " instead of " +
                  std::to_string(N) + ")");
  }
}

void MSequenceReference::sample(double t, double& r, double& r_dot, double& r_ddot) const {
  // Bit j covers [j hold, (j+1) hold); a tiny epsilon keeps t = j hold on bit j despite rounding.
  const double x = t / p_.hold;
  double jd = std::floor(x + 1e-9);
  if (jd < 0) jd = 0;
  const std::size_t j = static_cast<std::size_t>(std::fmod(jd, static_cast<double>(bits_.size())));
  r = p_.offset + (bits_[j] ? p_.amplitude : -p_.amplitude);
  r_dot = r_ddot = 0.0;
}

double MSequenceReference::nextBreak(double t) const {
  // Chip j covers [j hold, (j+1) hold) (with sample()'s epsilon); the value may stay the same
  // across an edge, which costs only a restart.
  const double j = std::floor(std::max(0.0, t) / p_.hold + 1e-9);
  return (j + 1.0) * p_.hold;
}

void MSequenceReference::peaks(double& r, double& r_dot, double& r_ddot) const {
  r = std::abs(p_.offset) + std::abs(p_.amplitude);
  r_dot = r_ddot = 0.0;
}

}  // namespace fel
