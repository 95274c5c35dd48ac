// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/hot_path.hpp"

namespace fel {
namespace graph {

__thread int hot_path_depth = 0;

}  // namespace graph
}  // namespace fel
