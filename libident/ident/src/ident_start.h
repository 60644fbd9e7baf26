#pragma once
// Start values for the output-error fit (phase_identification.h, steps 1
// and 2): the linear equation-error fit, and NLopt's global search.

#include <array>
#include <vector>

#include "ident_problem.h"

namespace gmaw::ident_internal {

// Physical ranges of theta: the local fit keeps to the wide ones (values
// outside have never been seen on a welding circuit and only let a flat
// cost run off to overflow); the global search samples the narrow ones.
struct ParameterBounds {
  std::array<double, kMaxPhaseParameters> lower{};
  std::array<double, kMaxPhaseParameters> upper{};
};
ParameterBounds LocalBounds(Phase phase);
ParameterBounds GlobalBounds(Phase phase);

// Equation-error estimates of theta (clamped to the local bounds). The
// arc has one: the integrated equation, or, when that is not physical, the
// straight line u_arc = E_ac + R_arc i through the logged joint voltage.
// The short circuit has the exact integrated equation's and that of its
// expansion for short circuits short beside R2 C (when physical), or else
// R_1 from the circuit without C and R_2 = R_1 with R_2 C of 1, 10 and 100
// mean short circuits.
std::vector<std::array<double, kMaxPhaseParameters>> EquationErrorCandidates(
    const IdentificationData& data, const SourceParameters& known);

// The candidate with the lowest output-error cost, each segment's initial
// current optimal, and those initial currents (by segment), which the fit
// then starts from.
struct StartPoint {
  std::array<double, kMaxPhaseParameters> theta{};
  std::vector<double> initial_currents_A;
};
StartPoint ChooseStart(PhaseModel& model,
                       const std::vector<std::array<double, kMaxPhaseParameters>>& candidates,
                       const ResidualWeights& weights);

// CRS2 (NLopt GN_CRS2_LM, fixed seed) on ln(theta) within GlobalBounds,
// from `start`, over at most 24 evenly spread segments; returns the best
// point it saw, or `start` when that is better.
std::array<double, kMaxPhaseParameters> GlobalSearch(
    PhaseModel& model, const std::array<double, kMaxPhaseParameters>& start,
    const ResidualWeights& weights, int max_evaluations);

}  // namespace gmaw::ident_internal
