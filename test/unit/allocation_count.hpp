// SPDX-License-Identifier: BSD-3-Clause
/// @file allocation_count.hpp
/// The heap allocations of fel_unit_tests so far: test_allocation.cpp's malloc, calloc and
/// realloc count every one of the process (operator new, std::string and Eigen end there). A
/// test takes the difference around the code it checks.
#pragma once

namespace fel_test {
unsigned long long allocations();
}  // namespace fel_test
