#pragma once
// The exact plant of switched_plant.h together with its exact derivatives
// with respect to the identified parameters, so that the output-error fit
// needs neither finite differences nor a second plant.
//
// A phase's parameter vector theta (paper, Problem 1):
//   short circuit: theta_sc = (R_1, R_2, C)      arc: theta_ea = (R_arc, E_ac)
// The fit works in ln(theta) so that every parameter stays positive; all
// derivatives here are with respect to ln(theta_j), i.e. theta_j d/dtheta_j.
//
// With M = [A B; 0 0] h (switched_plant.h), exp(M) = [Phi Gamma; 0 I]. Its
// derivative along dM_j = d M / d ln(theta_j) is the upper-right block of
// the block-triangular exponential (Van Loan, 1978):
//
//   exp([ M  dM_j ]) = [ exp(M)  d exp(M)/d ln(theta_j) ]
//      [ 0   M    ]    [ 0       exp(M)                 ]
//
// so dPhi_j and dGamma_j are exact to rounding. All parameters share one
// exponential of size 4 (p+1).

#include <array>
#include <string>

#include <Eigen/Core>

#include "gmaw/model/circuit_model.h"
#include "gmaw/model/switched_plant.h"

namespace gmaw {

inline constexpr int kMaxPhaseParameters = 3;

// 3 for the short circuit, 2 for the arc.
int PhaseParameterCount(Phase phase);
// The JSON keys of theta in order: "R1_ohm", "R2_ohm", "C_F" / "R_arc_ohm",
// "E_ac_V".
const char* PhaseParameterName(Phase phase, int j);

// theta of `phase` read from, and written into, a circuit model.
std::array<double, kMaxPhaseParameters> PhaseParameters(
    const CircuitModel& model, Phase phase);
void SetPhaseParameters(Phase phase,
                        const std::array<double, kMaxPhaseParameters>& theta,
                        CircuitModel* model);

// Phi, Gamma of one step and their derivatives with respect to ln(theta_j),
// j < PhaseParameterCount(phase).
struct DiscretePhaseSensitivity {
  DiscretePhase plant;
  int parameter_count = 0;
  std::array<Eigen::Matrix2d, kMaxPhaseParameters> dPhi;
  std::array<Eigen::Matrix2d, kMaxPhaseParameters> dGamma;
};

// Throws std::invalid_argument for step_s <= 0 or a non-physical model.
DiscretePhaseSensitivity DiscretisePhaseWithSensitivity(
    const CircuitModel& model, Phase phase, double step_s);

}  // namespace gmaw
