// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/io/trace_writer.hpp"

#include <stdexcept>

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace fel {
namespace config {

TraceWriter::TraceWriter(int channels, int inputs, int states, int decimation, int theta_size)
    : m_(channels), n_(inputs), nx_(states), dec_(std::max(1, decimation)), nth_(theta_size) {}

std::string TraceWriter::header() const {
  std::ostringstream h;
  h << "t";
  auto cols = [&h](const char* name, int n) {
    for (int i = 0; i < n; ++i) h << ',' << name << '_' << i;
  };
  cols("r", m_);
  cols("w", m_);
  cols("fb_reference", m_);
  cols("y", m_);
  cols("e", m_);
  cols("u_fb", n_);
  cols("u_ff", n_);
  cols("u", n_);
  cols("x", nx_);
  cols("theta", nth_);
  h << '\n';
  return h.str();
}

void TraceWriter::add(const StepSignals& s, const Vec* theta) {
  if (s.k % static_cast<unsigned long long>(dec_) != 0) return;
  char buf[32];
  std::string line;
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.17g", v);
    line += buf;
  };
  std::snprintf(buf, sizeof buf, "%.9g", s.t);
  line += buf;
  auto vec = [&](const Vec& v, int n) {
    for (int i = 0; i < n; ++i) num(i < v.size() ? v(i) : 0.0);
  };
  vec(s.ref.r, m_);
  vec(s.w, m_);
  vec(s.fb_reference, m_);
  vec(s.y, m_);
  vec(s.e, m_);
  vec(s.u_fb, n_);
  vec(s.u_ff, n_);
  vec(s.u, n_);
  vec(s.x, nx_);
  if (nth_) vec(theta ? *theta : Vec(), nth_);
  line += '\n';
  body_ += line;
  ++rows_;
  if (file_ && body_.size() >= kBuffer) {
    file_->write(body_);
    body_.clear();  // keeps its capacity
  }
}

TraceWriter::~TraceWriter() = default;

void TraceWriter::streamTo(const std::string& path) {
  file_ = std::make_unique<StreamingFile>(path);
  file_->write(header() + body_);
  body_.clear();
  body_.reserve(kBuffer + 4096);
}

std::string TraceWriter::csv() const {
  if (file_) throw std::logic_error("TraceWriter::csv(): the trace is streamed to " + file_->path());
  return header() + body_;
}

void TraceWriter::commit() {
  if (!file_) throw std::logic_error("TraceWriter::commit(): not streaming");
  file_->write(body_);
  body_.clear();
  file_->commit();
}

}  // namespace config
}  // namespace fel
