// SPDX-License-Identifier: BSD-3-Clause
// The adapters' per-step callbacks allocate nothing in steady state (issue #12). The plant,
// reference, feedback controller and compensator nodes of an experiment run in this process,
// in lockstep and in realtime mode, on one spinner thread (as nodelets in a single-threaded
// manager; realtime: plus the plant's wall-clock thread); a counting
// malloc counts the allocations made inside our per-step code.
//
// What is counted: every malloc / calloc / realloc made while the calling thread is inside a
// HotPath scope (hot_path.hpp), i.e. inside one of the per-step entry points: the plant's
// onCommand and its realtime loop's iterations, the controller's onPlant / onFeedforward /
// onReference, the compensator's onReference / onFeedback, the reference's onPlant. That covers
// our adapter code and the core it calls (plant, controller, compensator and law steps, input
// checks, message buffers, step rings, timing statistics, logging that does not log).
// What is not counted: the calls into roscpp made from there (publish(), inside a RosCall
// scope): roscpp serializes into a new buffer and allocates its own shared pointers per
// message, per subscriber link, and delivers the message to the subscriber's queue; also not
// counted: roscpp's receive side before our callback is entered (deserializing the message,
// the MessageEvent), the 50 ms start-up timers, the diagnostics lane (its own thread, no
// HotPath) and the test's own subscriber.
// Steady state: the count is armed when the plant has published step kWarmup (message pools
// and rings have taken their size, the input counters their topics) and disarmed kTail steps
// before the horizon (the nodes log their timing summaries at the end). Scheduled events are
// removed from the runs: a plant parameter change or a law switch is not per-step work. The
// divergence guard's periodic checkpoints (every compensator.guard.checkpoint_steps updates) are
// per-step callbacks' work and counted: the test checks that the window holds at least one.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <execinfo.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "feedback_error_learning/LoopStatus.h"
#include "feedback_error_learning/PlantOutput.h"
#include "feedback_error_learning/core/laws/learning_guard.hpp"
#include "feedback_error_learning/ros/compensator_node.hpp"
#include "feedback_error_learning/ros/feedback_controller_node.hpp"
#include "feedback_error_learning/ros/hot_path.hpp"
#include "feedback_error_learning/ros/plant_node.hpp"
#include "feedback_error_learning/ros/reference_node.hpp"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
}

namespace {
std::atomic<bool> g_armed{false};
std::atomic<unsigned long long> g_counted{0};
constexpr int kTraces = 4, kDepth = 24;
void* g_trace[kTraces][kDepth];
int g_trace_len[kTraces];
__thread bool t_in_hook = false;  // backtrace() may allocate: not recursively counted

inline void count() {
  if (!g_armed.load(std::memory_order_relaxed) || t_in_hook || fel::graph::hot_path_depth <= 0) return;
  t_in_hook = true;
  const unsigned long long i = g_counted.fetch_add(1);
  if (i < kTraces) g_trace_len[i] = backtrace(g_trace[i], kDepth);
  t_in_hook = false;
}
}  // namespace

extern "C" void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}

namespace {

namespace msg = feedback_error_learning;
using fel::graph::CompensatorNode;
using fel::graph::FeedbackControllerNode;
using fel::graph::PlantNode;
using fel::graph::ReferenceNode;

constexpr unsigned long long kWarmup = 500, kTail = 100;

struct GraphRun {
  unsigned long long allocations = 0, steps_counted = 0, last_step = 0;
  unsigned long long guard_checkpoints = 0;  ///< the guard's periodic checkpoints in the window
  bool guard_enabled = true;
  bool finished = false;
};

/// Runs the graph of namespace `ns` (its experiment loaded by allocation_nodes.test) for
/// `horizon` s without its events; the allocations inside our per-step code in steady state.
GraphRun runGraph(const std::string& ns, double horizon, const std::string& mode) {
  ros::param::del(ns + "/simulation/events");
  ros::param::set(ns + "/simulation/horizon", horizon);
  ros::param::set(ns + "/simulation/mode", mode);
  if (mode == "realtime") {
    // The FB-only fallback and the command loss are faults, not per-step work (they log): a
    // loaded machine must not reach them in 3 s, so their timeouts are the whole run.
    ros::param::set(ns + "/simulation/realtime/compensator_timeout", 100000);
    ros::param::set(ns + "/simulation/realtime/command_timeout", 100000);
  }
  double Ts = 1e-3;
  ros::param::get(ns + "/simulation/Ts", Ts);
  const auto n = static_cast<unsigned long long>(std::llround(horizon / Ts));
  GraphRun run;
  std::atomic<unsigned long long> armed_at{0}, disarmed_at{0}, last{0};
  std::atomic<bool> finished{false};
  ros::NodeHandle nh(ns);
  // the test's subscribers: arm / disarm the count at steps of the plant (no HotPath: not counted)
  ros::Subscriber out = nh.subscribe<msg::PlantOutput>("plant/output", 0, [&](const msg::PlantOutput::ConstPtr& m) {
    last = m->step;
    if (m->step == kWarmup) {
      g_counted = 0;
      g_armed = true;
      armed_at = m->step;
    } else if (m->step + kTail == n) {
      g_armed = false;
      disarmed_at = m->step;
    }
  });
  ros::Subscriber st = nh.subscribe<msg::LoopStatus>("plant/loop_status", 10, [&](const msg::LoopStatus::ConstPtr& m) {
    if (m->finished) finished = true;
  });
  {
    ros::NodeHandle pnh_plant(ns + "/plant"), pnh_ref(ns + "/reference"), pnh_fb(ns + "/feedback_controller"),
        pnh_comp(ns + "/compensator");
    auto compensator = std::make_unique<CompensatorNode>(nh, pnh_comp);
    auto controller = std::make_unique<FeedbackControllerNode>(nh, pnh_fb);
    auto reference = std::make_unique<ReferenceNode>(nh, pnh_ref);
    auto plant = std::make_unique<PlantNode>(nh, pnh_plant);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
    while (!finished && ros::ok() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    g_armed = false;
  }
  run.finished = finished;
  run.last_step = last;
  run.allocations = g_counted;
  run.steps_counted = disarmed_at > armed_at ? disarmed_at - armed_at : 0;
  // The guard's checkpoints in the window: updates k + 1 (the update of step k) that are a
  // multiple of the period, the core's default unless the experiment sets it.
  int period = static_cast<int>(fel::GuardParams().checkpoint_steps);
  ros::param::get(ns + "/compensator/guard/checkpoint_steps", period);
  ros::param::get(ns + "/compensator/guard/enabled", run.guard_enabled);
  for (unsigned long long k = armed_at; period > 0 && k < disarmed_at; ++k)
    run.guard_checkpoints += (k + 1) % static_cast<unsigned long long>(period) == 0;
  std::printf("%s: %llu steps, %llu allocations inside the per-step callbacks in steps %llu..%llu (guard %s, "
              "%llu of its checkpoints in the window)\n",
              ns.c_str(), n, run.allocations, armed_at.load(), disarmed_at.load(), run.guard_enabled ? "on" : "off",
              run.guard_enabled ? run.guard_checkpoints : 0ULL);
  for (unsigned long long i = 0; i < std::min<unsigned long long>(run.allocations, kTraces); ++i) {
    std::printf("allocation %llu:\n", i + 1);
    std::fflush(stdout);
    backtrace_symbols_fd(g_trace[i], g_trace_len[i], 1);
  }
  return run;
}

TEST(NodeAllocation, TheCounterSeesOurAllocationsOnly) {
  std::vector<double>* v = nullptr;
  g_counted = 0;
  g_armed = true;
  {
    fel::graph::HotPath hot;
    {
      fel::graph::RosCall ros;  // roscpp's share: not counted
      v = new std::vector<double>(64);
    }
    EXPECT_EQ(g_counted.load(), 0u);
    delete v;
    v = new std::vector<double>(64);  // ours
  }
  g_armed = false;
  delete v;
  EXPECT_GE(g_counted.load(), 1u);
}

// Each experiment: the law family and plant type that its nodes run per step.
class NodeAllocationRuns : public ::testing::TestWithParam<const char*> {};

TEST_P(NodeAllocationRuns, PerStepCallbacksAllocateNothing) {
  const std::string ns = GetParam();
  // alloc_rt_*: the same in realtime mode (the plant's wall-clock loop, held inputs, late steps,
  // the controller on the latest feedforward, the compensator catching up)
  const GraphRun r = runGraph("/" + ns, 3.0, ns.rfind("alloc_rt_", 0) == 0 ? "realtime" : "lockstep");
  ASSERT_TRUE(r.finished) << "the run did not finish (last plant step " << r.last_step << ")";
  EXPECT_GT(r.steps_counted, 2000u);
  if (r.guard_enabled) {
    EXPECT_GE(r.guard_checkpoints, 1u) << "no guard checkpoint in the counted steps";
  }
  EXPECT_EQ(r.allocations, 0u) << "allocations inside our per-step callbacks (backtraces above)";
}

// alloc_linear: noguchi_3_3_alpha3 (linear FEL, prefilter, SISO servo); alloc_vfel: noguchi_5_5_1;
// alloc_nn: morita_5_2_load_step (neural-network FEL, PID); alloc_mimo: noguchi_3_4_4_carts;
// alloc_rt_linear, alloc_rt_nn: the first and the third in realtime mode
INSTANTIATE_TEST_SUITE_P(Experiments, NodeAllocationRuns,
                         ::testing::Values("alloc_linear", "alloc_vfel", "alloc_nn", "alloc_mimo", "alloc_rt_linear",
                                           "alloc_rt_nn"));

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_allocation_nodes");
  ros::NodeHandle nh;
  void* warm[2];
  backtrace(warm, 2);  // loads libgcc's unwinder now, not inside the hook
  ros::AsyncSpinner spinner(1);  // every callback of the graph on one thread, in order
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return rc;
}
