// SPDX-License-Identifier: BSD-3-Clause
// The ROS-free input checks every node applies (issue #11, "every input checked"); the node graph
// side is test/ros/injection.test.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "feedback_error_learning/core/sim/input_check.hpp"

using namespace fel;

TEST(InputCheck, VectorsAndSteps) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(checkVector({1.0, 2.0}, 2), InputFault::kNone);
  EXPECT_EQ(checkVector({1.0}, 2), InputFault::kLength);
  EXPECT_EQ(checkVector({}, 2), InputFault::kLength);
  EXPECT_EQ(checkVector({}, 2, true), InputFault::kNone);  // an optional field may be empty
  EXPECT_EQ(checkVector({1.0, std::nan("")}, 2), InputFault::kNonFinite);
  EXPECT_EQ(checkVector({-inf, 1.0}, 2), InputFault::kNonFinite);
  EXPECT_EQ(checkVector({1.0, 2.0, std::nan("")}, 2), InputFault::kLength);  // the length first
  const unsigned long long top = std::numeric_limits<unsigned long long>::max();
  EXPECT_EQ(checkStep(5, 5, 105, false), InputFault::kNone);
  EXPECT_EQ(checkStep(4, 5, 105, false), InputFault::kOld);
  EXPECT_EQ(checkStep(106, 5, 105, false), InputFault::kFuture);
  EXPECT_EQ(checkStep(top, 5, 105, false), InputFault::kFuture);  // step 2^64 - 1
  EXPECT_EQ(checkStep(7, 5, 105, true), InputFault::kDuplicate);
  EXPECT_STREQ(inputFaultName(InputFault::kForeign), "foreign_publisher");
}

TEST(InputCheck, CountsPerTopicAndCause) {
  InputCounts c;
  c.accept("plant/output");
  EXPECT_EQ(c.refuse("plant/output", InputFault::kLength), 1u);
  EXPECT_EQ(c.refuse("plant/output", InputFault::kLength), 2u);
  EXPECT_EQ(c.refuse("reference/output", InputFault::kFuture), 1u);
  EXPECT_EQ(c.refused("plant/output", InputFault::kLength), 2u);
  EXPECT_EQ(c.refused("plant/output", InputFault::kFuture), 0u);
  EXPECT_EQ(c.refusedTotal(), 3u);
  EXPECT_EQ(c.accepted("plant/output"), 1u);
  EXPECT_EQ(c.refusedTable().size(), 2u);
}
