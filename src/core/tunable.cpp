// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/tunable.hpp"

#include <cstdio>

namespace fel {

std::string GainRange::text() const {
  auto num = [](double v) {
    if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  return std::string(lo_open || std::isinf(lo) ? "(" : "[") + num(lo) + ", " + num(hi) +
         (hi_open || std::isinf(hi) ? ")" : "]");
}

}  // namespace fel
