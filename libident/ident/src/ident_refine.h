#pragma once
// The output-error refinement (phase_identification.h, step 3): Ceres'
// Levenberg-Marquardt on one phase's compressed residual blocks, with the
// parameters that run onto a bound of their physical range held there.

#include <ceres/ceres.h>

#include "gmaw/ident/identification_options.h"
#include "ident_statistics.h"

namespace gmaw::ident_internal {

struct RefineResult {
  ceres::Solver::Summary summary;  // of the last solve
  int iterations = 0;              // over all solves
  double initial_cost = 0;         // of the first solve
};

// Refines the model's theta and point.initial_currents_A from where they
// are; the model is left at the result.
RefineResult Refine(PhaseModel& model, FitPoint& point,
                    const IdentificationOptions& options);

}  // namespace gmaw::ident_internal
