#pragma once
// estimator.type = truth: the true state passed through (a perfect estimator), as rotorftc has
// always flown: position, velocity, attitude and rates exact at every control step.
#include "rotorftc/estimation/estimator.hpp"

namespace rotorftc::estimation {

class TruthEstimator final : public Estimator {
 public:
  const char* name() const override { return "truth"; }
  void reset(const EstimatorInput& in, StateEstimate* out) override { update(in, out); }
  void update(const EstimatorInput& in, StateEstimate* out) override;
};

}  // namespace rotorftc::estimation
