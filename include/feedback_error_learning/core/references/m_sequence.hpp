// SPDX-License-Identifier: BSD-3-Clause
/// @file m_sequence.hpp
/// The M-sequence excitation (`reference.type: m_sequence`; control textbook Sec. 7.2.3).
/// Piecewise constant: r' = r'' = 0, including at the jumps.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/references/reference.hpp"

namespace fel {

/// M-sequence (maximal-length LFSR; control textbook Sec. 7.2.3, eq. (7.18)): bits
/// x_n = x_{n-p} XOR x_{n-q} over GF(2) with the primitive polynomial x^p + x^q + 1 (p > q >= 1),
/// seed x_1..x_p = the p-bit binary digits of `seed` (most significant first, not all 0).
/// Bit x_{j+1} is held over [j hold, (j+1) hold) and mapped to offset + amplitude (1) or
/// offset - amplitude (0). The period is N = 2^p - 1 bits, i.e. N hold seconds; over a period
/// there are 2^(p-1) ones and 2^(p-1) - 1 zeros (mean amplitude/N), the longest run is p bits.
/// The constructor generates one period and rejects taps that do not give the full period.
class MSequenceReference : public ReferenceChannel {
 public:
  struct Params {
    int bits = 7;        ///< p, in [2, 24]
    int taps = 1;        ///< q, in [1, p-1]
    double hold = 0.1;   ///< bit hold time [s], > 0
    double amplitude = 1.0;
    double offset = 0.0;
    std::uint32_t seed = 0;  ///< 0 = the default 100...0 (x_1 = 1, others 0); else in [1, 2^p - 1]
    void validate() const;
  };
  explicit MSequenceReference(Params p);
  std::string type() const override { return "m_sequence"; }
  void sample(double t, double& r, double& r_dot, double& r_ddot) const override;
  void peaks(double& r, double& r_dot, double& r_ddot) const override;
  double nextBreak(double t) const override;
  std::unique_ptr<ReferenceChannel> clone() const override { return std::make_unique<MSequenceReference>(*this); }

  /// One period of bits x_1..x_N (0/1).
  const std::vector<std::uint8_t>& bits() const { return bits_; }
  /// N = 2^p - 1.
  std::size_t period() const { return bits_.size(); }
  /// The bits of the first `n` steps of the recurrence (for tests; may exceed one period).
  static std::vector<std::uint8_t> generate(int p, int q, std::uint32_t seed, std::size_t n);
  /// A tap q that gives a full period for p (p in {2,...,7, 9, 10, 11, 15, 17, 18, 20}), from
  /// our table: the book gives only the example p = 3, q = 1; each pair was checked by running
  /// the LFSR. @throws Error for other p.
  static int defaultTaps(int p);

 private:
  Params p_;
  std::vector<std::uint8_t> bits_;
};

}  // namespace fel
