// SPDX-License-Identifier: BSD-3-Clause
/// @file learning_guard.hpp
/// The divergence guard of the compensator (issue #11): learning may help the feedback loop,
/// it must never make it worse than feedback alone. Per law, bounds on |Theta| (max abs entry
/// of the learned parameters), |u_ff| (max abs entry of the feedforward) and |epsilon| (the
/// learning error the law reports). When one is left or turns non-finite the guard trips:
/// learning freezes, the parameters roll back to the last good in-memory checkpoint, and the
/// law's safe output (LearningLaw::safeOutputInto: u_ff = 0, the feedback loop alone) replaces
/// its output until Compensator::setLearningEnabled(true) or a reset resumes.
///
/// Checkpoints: every `checkpoint_steps` updates the parameters (when within bounds) are
/// copied into one of two slots; a trip restores the older slot, taken between
/// checkpoint_steps and 2 checkpoint_steps updates before it (the newer one may already be on
/// its way out). The two slots keep their storage: a checkpoint swaps them and copies the
/// parameters into the one it reuses (LearningLaw::parametersInto), so once a law has its
/// first checkpoint (which sizes both slots) no checkpoint allocates (issue #12).
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "feedback_error_learning/core/types.hpp"

namespace fel {

class LearningLaw;

/// The bounds of one law (each > 0; infinity = that check off, non-finite values still trip).
struct GuardBounds {
  double theta = 0.0;    ///< max |Theta_ij|
  double u_ff = 0.0;     ///< max |u_ff_i| [plant input unit]
  double epsilon = 0.0;  ///< max |epsilon| (LearningLaw::epsilonNorm)
};

struct GuardParams {
  /// The documented defaults (doc/configuration.md, compensator.guard), set in the source.
  GuardParams();
  bool enabled = true;
  unsigned long long checkpoint_steps = 1000;  ///< in-memory checkpoint period [updates]
  GuardBounds defaults;                        ///< for every law not listed in `laws`
  std::map<std::string, GuardBounds> laws;     ///< per-law bounds
  /// @throws Error naming the key ("checkpoint_steps", "laws.<id>.theta_bound", ...).
  void validate() const;
  const GuardBounds& boundsFor(const std::string& law) const;
};

/// One trip: at which update (= step k of the run), of which law, why.
struct GuardTrip {
  unsigned long long step = 0;
  double t = 0.0;
  std::string law;
  std::string cause;
};

/// The guard's bookkeeping (owned by the Compensator, which applies its decisions).
class LearningGuard {
 public:
  LearningGuard() = default;
  explicit LearningGuard(GuardParams p);
  const GuardParams& params() const { return p_; }
  bool enabled() const { return p_.enabled; }

  /// The cause when `theta_max` (max |Theta|, inf when not finite), `eps` or the feedforward
  /// leave the bounds of `law`; empty when all is within. No allocation when within.
  std::string checkParameters(const std::string& law, double theta_max, double eps);
  std::string checkFeedforward(const std::string& law, const Vec& u_ff);
  /// The per-step forms (no string): true when within `b` (= boundsFor(law)), with the same
  /// margins kept; when false, checkParameters / checkFeedforward give the cause.
  bool parametersWithin(const GuardBounds& b, double theta_max, double eps) {
    const bool theta_ok = std::isfinite(theta_max), eps_ok = std::isfinite(eps);
    if (theta_ok && theta_max > max_theta_) max_theta_ = theta_max;
    if (eps_ok && eps > max_eps_) max_eps_ = eps;
    return theta_ok && !(theta_max > b.theta) && eps_ok && !(eps > b.epsilon);
  }
  bool feedforwardWithin(const GuardBounds& b, const Vec& u_ff) {
    double m = 0.0;
    for (Eigen::Index i = 0; i < u_ff.size(); ++i) {
      const double a = std::abs(u_ff[i]);
      if (!std::isfinite(a)) return false;
      if (a > m) m = a;
    }
    if (m > max_uff_) max_uff_ = m;
    return !(m > b.u_ff);
  }

  /// Records a trip; the caller rolls back and freezes.
  void trip(unsigned long long step, double t, const std::string& law, const std::string& cause);
  void clear() { tripped_ = false; }
  bool tripped() const { return tripped_; }
  const std::string& cause() const { return cause_; }
  const std::vector<GuardTrip>& trips() const { return trips_; }

  /// Largest values seen (within bounds or not) since construction: the margins.
  double maxTheta() const { return max_theta_; }
  double maxUff() const { return max_uff_; }
  double maxEpsilon() const { return max_eps_; }

  /// Checkpoint slots: `due` says whether a checkpoint is due after `updates` updates.
  bool checkpointDue(unsigned long long updates) const {
    return p_.checkpoint_steps > 0 && updates % p_.checkpoint_steps == 0;
  }
  /// Copies the parameters of `law` (id `id`) into the newer slot, the former newer one
  /// becoming the older. The first checkpoint of a law (none of its id in the newer slot) fills
  /// the newer slot and sizes the older one, unnamed; later ones swap the slots and copy in
  /// place: no allocation (the id is assigned into a string that held it or was reserved for it).
  void checkpoint(const std::string& id, const LearningLaw& law);
  /// Forgets the checkpoints (a trip resumed, a reset): the next update takes one. The slots
  /// keep their storage.
  void forgetCheckpoints();
  bool hasCheckpoint(const std::string& law) const { return newer_law_ == law; }
  /// The last good parameters of `law` (older slot if it is that law's, else newer); null if none.
  const std::map<std::string, Mat>* lastGood(const std::string& law) const;

 private:
  GuardParams p_;
  bool tripped_ = false;
  std::string cause_;
  std::vector<GuardTrip> trips_;
  double max_theta_ = 0.0, max_uff_ = 0.0, max_eps_ = 0.0;
  std::string older_law_, newer_law_;
  std::map<std::string, Mat> older_, newer_;
};

}  // namespace fel
