#pragma once
// What the fit's optimum says about itself: covariance and intervals,
// fit statistics, residual correlations, and the warnings of
// phase_identification.h.

#include <vector>

#include "gmaw/ident/phase_identification.h"
#include "ident_problem.h"

namespace gmaw::ident_internal {

// The optimum of one fit: theta is the model's present parameters.
struct FitPoint {
  std::vector<double> initial_currents_A;  // per segment
  bool initial_currents_free = true;
  ResidualWeights weights;
  double huber_delta = 0;  // 0: least squares
};

// Fills result->fit and result->residuals at the model's present theta.
void ComputeFit(const PhaseModel& model, const FitPoint& point,
                const IdentificationOptions& options,
                PhaseIdentification* result);

// ComputeFit, and result->parameters and correlation.
void ComputeStatistics(const PhaseModel& model, const FitPoint& point,
                       const IdentificationOptions& options,
                       PhaseIdentification* result);

// The warnings of an identified phase, in a welding engineer's words.
std::vector<std::string> IdentificationWarnings(
    const PhaseIdentification& result, const IdentificationOptions& options);

}  // namespace gmaw::ident_internal
