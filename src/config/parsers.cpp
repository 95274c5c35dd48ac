// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/parsers.hpp"

#include "feedback_error_learning/core/size_limits.hpp"

#include <string>
#include <vector>

namespace fel {
namespace config {

TransferFunction parseTf(const ConfigNode& n) {
  if (n.isScalar()) return TransferFunction::gain(n.asDouble());
  n.allowKeys({"num", "den"});
  const Polynomial num = n["num"].asPolynomial();
  const Polynomial den = n["den"].asPolynomial();
  return n.wrap([&] { return TransferFunction(num, den); });
}

TfMatrix parseTfMatrix(const ConfigNode& n, int broadcast) {
  if (n.isMap() && n.has("diag")) {
    n.allowKeys({"diag"});
    const ConfigNode d = n["diag"];
    std::vector<TransferFunction> e;
    for (size_t i = 0; i < d.size(); ++i) e.push_back(parseTf(d.at(i)));
    if (e.size() == 1 && broadcast > 1) e.assign(static_cast<size_t>(broadcast), e[0]);
    return TfMatrix::diagonal(e);
  }
  if (n.isSequence()) {
    const size_t rows = n.size();
    if (rows == 0) n.fail("empty transfer matrix");
    if (!n.at(0).isSequence()) n.fail("expected a list of rows (each a list of transfer functions)");
    const size_t cols = n.at(0).size();
    TfMatrix m(static_cast<int>(rows), static_cast<int>(cols));
    for (size_t i = 0; i < rows; ++i) {
      const ConfigNode row = n.at(i);
      if (!row.isSequence() || row.size() != cols)
        row.fail("every row needs " + std::to_string(cols) + " entries");
      for (size_t j = 0; j < cols; ++j) m(static_cast<int>(i), static_cast<int>(j)) = parseTf(row.at(j));
    }
    return m;
  }
  const TransferFunction g = parseTf(n);
  if (broadcast > 1) return TfMatrix::diagonal(std::vector<TransferFunction>(static_cast<size_t>(broadcast), g));
  return TfMatrix(g);
}

StateSpace parseSs(const ConfigNode& n) {
  n.allowKeys({"A", "B", "C", "D"});
  StateSpace ss;
  ss.A = n["A"].asMatrix();
  ss.B = n["B"].asMatrix();
  ss.C = n["C"].asMatrix();
  if (ss.C.cols() == 1 && ss.A.rows() > 1) ss.C.transposeInPlace();  // a row given as a flat list
  ss.D = n.has("D") ? n["D"].asMatrix() : Mat::Zero(ss.C.rows(), ss.B.cols());
  n.wrap([&] { ss.validate(); return 0; });
  return ss;
}

Hold parseHold(const ConfigNode& n, Hold absent) {
  if (!n.defined()) return absent;
  return n.wrap([&] { return parseHoldName(n.asString()); });
}

Integrator parseIntegrator(const ConfigNode& n) {
  if (!n.defined()) return Integrator::kZoh;
  return n.asEnum({"zoh", "rk4"}) == "rk4" ? Integrator::kRk4 : Integrator::kZoh;
}

double parseFrequency(const ConfigNode& n, double def) {
  if (n.has("frequency") && n.has("period")) n.fail("give 'frequency' [Hz] or 'period' [s], not both");
  if (n.has("period")) {
    const double T = n["period"].asDouble();
    if (!(T > 0)) n["period"].fail("must be > 0 [s]");
    return 1.0 / T;
  }
  if (!n.has("frequency") && def > 0) return def;
  const double f = n["frequency"].asDouble();
  if (!(f > 0)) n["frequency"].fail("must be > 0 [Hz]");
  return f;
}

Vec perChannel(const ConfigNode& n, int m) {
  const Vec v = n.asVector();
  if (v.size() == 1) return Vec::Constant(m, v(0));
  if (v.size() != m)
    n.fail("has " + std::to_string(v.size()) + " entries, the loop has " + std::to_string(m) +
           " channels (give one number or one per channel)");
  return v;
}

std::vector<std::string> parseNameList(const ConfigNode& n) {
  if (!n.isSequence() || n.size() == 0) n.fail("expected a non-empty list of names");
  if (n.size() > limits::kMaxTopics)
    n.fail("has " + std::to_string(n.size()) + " entries, above the bound of " + std::to_string(limits::kMaxTopics));
  std::vector<std::string> v;
  for (size_t i = 0; i < n.size(); ++i) {
    const ConfigNode e = n.at(i);
    v.push_back(e.asString());
    if (v.back().empty()) e.fail("empty name");
  }
  return v;
}

}  // namespace config
}  // namespace fel
