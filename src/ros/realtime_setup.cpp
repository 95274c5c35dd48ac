// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/realtime_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/syscall.h>

#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <vector>

namespace fel {
namespace graph {

namespace {
std::string errorText(int err) { return std::strerror(err); }

bool memoryLocked() {  // VmLck of the process > 0
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmLck:", 0) == 0) return std::stol(line.substr(6)) > 0;
  return false;
}
}  // namespace

namespace {
std::mutex& exemptMutex() {
  static std::mutex m;
  return m;
}
std::set<pid_t>& exemptThreads() {
  static std::set<pid_t> s;
  return s;
}
}  // namespace

void exemptThisThreadFromRealtime() {
  const pid_t tid = static_cast<pid_t>(syscall(SYS_gettid));
  {
    std::lock_guard<std::mutex> lock(exemptMutex());
    exemptThreads().insert(tid);
  }
  sched_param p{};
  p.sched_priority = 0;
  sched_setscheduler(0, SCHED_OTHER, &p);  // from SCHED_FIFO, if it inherited it; never refused
}

std::string applyRealtime(const RealtimeSetup& s, const std::string& node, bool process_wide) {
  std::ostringstream problems;
  const auto say = [&problems](const std::string& what) {
    if (problems.tellp() > 0) problems << "; ";
    problems << what;
  };
  if (s.lock_memory && process_wide && mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    say("mlockall refused: " + errorText(errno));
  // The calling thread and, process_wide, every thread the process has now (roscpp's poll
  // thread delivers the messages; a spinner runs the callbacks); later threads inherit.
  std::vector<pid_t> tids;
  if (process_wide) {
    if (DIR* d = opendir("/proc/self/task")) {
      while (dirent* e = readdir(d))
        if (e->d_name[0] != '.') tids.push_back(static_cast<pid_t>(std::stol(e->d_name)));
      closedir(d);
    }
  }
  {  // the recorder's data thread stays SCHED_OTHER (exemptThisThreadFromRealtime)
    std::lock_guard<std::mutex> lock(exemptMutex());
    tids.erase(std::remove_if(tids.begin(), tids.end(), [](pid_t t) { return exemptThreads().count(t) > 0; }),
               tids.end());
  }
  if (tids.empty()) tids.push_back(0);  // 0: the calling thread
  const auto a = s.cpu_affinity.find(node);
  if (a != s.cpu_affinity.end()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int c : a->second) CPU_SET(c, &set);
    for (pid_t t : tids)
      if (sched_setaffinity(t, sizeof(set), &set) != 0 && errno != ESRCH) {
        say("CPU affinity refused: " + errorText(errno));
        break;
      }
  }
  if (s.priority > 0) {
    sched_param p{};
    p.sched_priority = s.priority;
    for (pid_t t : tids)
      if (sched_setscheduler(t, SCHED_FIFO, &p) != 0 && errno != ESRCH) {
        say("SCHED_FIFO " + std::to_string(s.priority) + " refused: " + errorText(errno));
        break;
      }
  }
  return problems.str();
}

std::string describeRealtime() {
  int policy = 0;
  sched_param p{};
  pthread_getschedparam(pthread_self(), &policy, &p);
  std::ostringstream o;
  o << (policy == SCHED_FIFO ? "SCHED_FIFO " + std::to_string(p.sched_priority)
                             : policy == SCHED_RR ? "SCHED_RR " + std::to_string(p.sched_priority) : "SCHED_OTHER");
  cpu_set_t set;
  CPU_ZERO(&set);
  if (pthread_getaffinity_np(pthread_self(), sizeof(set), &set) == 0) {
    o << ", CPUs ";
    bool first = true;
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) {
        o << (first ? "" : ",") << c;
        first = false;
      }
  }
  o << (memoryLocked() ? ", memory locked" : ", memory not locked");
  return o.str();
}

}  // namespace graph
}  // namespace fel
