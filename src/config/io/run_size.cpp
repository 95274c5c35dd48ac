// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/io/run_size.hpp"

#include <sys/statvfs.h>
#include <unistd.h>

#include <cstdio>

#include "feedback_error_learning/config/config_node.hpp"

namespace fel {
namespace config {

namespace {
std::string bytes(unsigned long long b) {
  char buf[48];
  const double v = static_cast<double>(b);
  if (v >= 1e9) std::snprintf(buf, sizeof buf, "%.3g GB", v / 1e9);
  else if (v >= 1e6) std::snprintf(buf, sizeof buf, "%.3g MB", v / 1e6);
  else std::snprintf(buf, sizeof buf, "%llu bytes", b);
  return buf;
}
}  // namespace

unsigned long long RunSize::traceBytes() const {
  if (!trace) return 0;
  const unsigned long long rows = steps / static_cast<unsigned long long>(decimation < 1 ? 1 : decimation) + 1;
  return rows * static_cast<unsigned long long>(traceColumns()) * 25ULL;
}

unsigned long long RunSize::historyBytes() const {
  if (!history) return 0;
  return (steps + 1) * static_cast<unsigned long long>(5 * channels + 3 * inputs) * 8ULL;
}

unsigned long long freeBytes(const std::string& dir) {
  std::string d = dir.empty() ? "." : dir;
  for (;;) {
    struct statvfs st;
    if (::statvfs(d.c_str(), &st) == 0)
      return static_cast<unsigned long long>(st.f_bavail) * static_cast<unsigned long long>(st.f_frsize);
    const auto slash = d.find_last_of('/');
    if (slash == std::string::npos) d = ".";
    else if (slash == 0) d = "/";
    else d = d.substr(0, slash);
    if (d == "/" || d == ".") {
      if (::statvfs(d.c_str(), &st) == 0)
        return static_cast<unsigned long long>(st.f_bavail) * static_cast<unsigned long long>(st.f_frsize);
      return ~0ULL;
    }
  }
}

unsigned long long physicalMemory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return ~0ULL;
  return static_cast<unsigned long long>(pages) * static_cast<unsigned long long>(page);
}

void checkRunSize(const RunSize& s, const std::string& out_dir, unsigned long long memory,
                  unsigned long long free_disk) {
  const unsigned long long trace = s.traceBytes(), history = s.historyBytes();
  const std::string what = std::to_string(s.steps) + " steps";
  // The trace is streamed to disk as it goes (TraceWriter: at most 64 KiB held), so only the
  // histories count against the memory.
  if (history > memory)
    throw ConfigError("simulation.horizon",
                      what + " need about " + bytes(history) + " of histories (simulation.record_history)" +
                          " in memory, more than the " + bytes(memory) +
                          " of this machine (shorten the horizon, raise simulation.decimation or set "
                          "record_history: false)");
  if (trace > free_disk)
    throw ConfigError("simulation.horizon",
                      what + " give a trace of about " + bytes(trace) + " (" + std::to_string(s.traceColumns()) +
                          " columns, every " + std::to_string(s.decimation) + " steps), more than the " +
                          bytes(free_disk) + " free in " + out_dir +
                          " (shorten the horizon or raise simulation.decimation)");
}

void checkRunSize(const RunSize& s, const std::string& out_dir) {
  checkRunSize(s, out_dir, physicalMemory(), s.trace ? freeBytes(out_dir) : ~0ULL);
}

}  // namespace config
}  // namespace fel
