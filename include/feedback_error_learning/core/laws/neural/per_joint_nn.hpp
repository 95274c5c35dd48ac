// SPDX-License-Identifier: BSD-3-Clause
/// @file per_joint_nn.hpp
/// Morita's single-channel NN laws (nn_fel.hpp) on an m-channel loop with m inputs (e.g. the
/// 2-link arm): m independent copies of the same law, copy j fed only its channel's signals:
/// its network sees (r_j, r_j', r_j''), its output is u_ff,j, its teaching signal is u_fb,j and
/// (nn_integrated) its threshold test is on |e_j|. No copy sees another channel: the coupling
/// between the joints is left to the feedback controller (a MIMO network is the alternative the
/// comparison did not build; see doc/comparison.md).
///
/// Parameter blocks: the copies' blocks prefixed "joint<j>." ("joint0.W", "joint1.V", ...).
/// loadTrained() takes such a file, or a single-channel one (blocks "W", "V", ...), which it
/// loads into every copy. Run-time gains (eta, alpha, epsilon, n_epsilon) apply to all copies.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/laws/neural/nn_fel.hpp"

namespace fel {

class PerJointNnLaw : public LearningLaw {
 public:
  /// @pre at least one copy, all in the same mode. @throws Error otherwise.
  explicit PerJointNnLaw(std::vector<NnFelLaw> joints);

  /// The copies' id (nn_online / nn_offline / nn_integrated).
  std::string id() const override { return joints_[0].id(); }
  int numChannels() const override { return static_cast<int>(joints_.size()); }
  int numInputs() const override { return static_cast<int>(joints_.size()); }
  void outputInto(const LawInput& in, LawOutput& out) const override;
  bool usesReferenceRates() const override { return true; }  ///< the network reads r, r', r''
  void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) override;
  void reset() override;
  /// theta: row j = copy j's V (1 x hidden).
  LawStatus status() const override;
  /// Tracks r with u_ff = 0.
  void safeOutputInto(const LawInput& in, LawOutput& out) const override;
  double parameterMaxAbs() const override;
  /// max_j |u_fb,j| of the last update.
  double epsilonNorm() const override;
  std::map<std::string, Mat> parameters() const override;
  void parametersInto(std::map<std::string, Mat>& out) const override;
  /// @throws Error naming the block (unknown prefix or block, wrong size); nothing changes then.
  void setParameters(const std::map<std::string, Mat>& p) override;
  std::vector<TunableGain> gains() const override { return joints_[0].gains(); }
  void setGain(const std::string& name, double value) override;
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<PerJointNnLaw>(*this); }

 protected:
  /// Each joint's network state under "joint<i>.".
  void saveState(StateWriter& w) const override;
  void loadState(const StateReader& r) override;

 public:

  /// Trained weights as the new initial weights of every copy (NnFelLaw::loadTrained per copy).
  void loadTrained(const std::map<std::string, Mat>& p);
  const NnFelLaw& joint(int j) const { return joints_.at(static_cast<size_t>(j)); }

 private:
  /// Copy j's share of in (r_j, r_j', r_j''; t) into sub_in_[j].
  void split(const LawInput& in) const;
  /// Per-copy blocks of a prefixed map; a map without prefixes goes to every copy.
  std::vector<std::map<std::string, Mat>> splitBlocks(const std::map<std::string, Mat>& p) const;

  std::vector<NnFelLaw> joints_;
  mutable std::vector<LawInput> sub_in_;
  mutable std::vector<LawOutput> sub_out_;
  std::vector<LawFeedback> sub_fb_;
};

}  // namespace fel
