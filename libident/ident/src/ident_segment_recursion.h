#pragma once
// The segment simulation of identification_segment.h with its forward
// sensitivities, written once and used by the prediction, the Ceres cost
// and the covariance. With S_j = dx/d ln(theta_j) and z = dx/d i_0:
//
//   S_j[n+1] = dPhi_j x[n] + Phi S_j[n] + dGamma_j u[n]     S_j = 0 at the switch
//   z[n+1]   = Phi z[n]                                     z = [1, 0] at the switch
//
// and the joint voltage u_hat = c^T x + d with c, d from the phase. The arc
// keeps v_c = 0, so its recursion runs on the current alone; the number of
// parameters is a compile-time constant in each phase's loop.

#include <Eigen/Core>

#include "gmaw/ident/identification_segment.h"

namespace gmaw::ident_internal {

// Which derivatives a recursion carries along with the prediction: the
// initial current's alone are a fraction of the cost of all.
enum class Derivatives { kNone, kInitialCurrent, kAll };

// One sample's prediction; the derivative members are set only when the
// recursion carries them.
struct SamplePrediction {
  double current_A = 0;
  double voltage_V = 0;
  double current_d_theta[kMaxPhaseParameters] = {0, 0, 0};
  double voltage_d_theta[kMaxPhaseParameters] = {0, 0, 0};
  double current_d_i0 = 0;
  double voltage_d_i0 = 0;
};

// Short circuit: x = [i, v_c], u_hat = R_1 i + v_c, theta = (R_1, R_2, C).
template <Derivatives kDerivatives, typename Sink>
void RunShortCircuitRecursion(const CircuitModel& model,
                              const DiscretePhaseSensitivity* steps,
                              const IdentificationSegment& segment, double i0_A,
                              Sink&& sink) {
  constexpr int p = 3;
  const double R1 = model.short_circuit.R1_ohm;
  Eigen::Vector2d x(i0_A, 0.0);
  Eigen::Vector2d S[p] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                          Eigen::Vector2d::Zero()};
  Eigen::Vector2d z(1.0, 0.0);
  const auto advance = [&](const DiscretePhaseSensitivity& step, double e_w) {
    if constexpr (kDerivatives == Derivatives::kAll) {
      for (int j = 0; j < p; ++j) {
        S[j] = step.dPhi[j] * x + step.plant.Phi * S[j] +
               step.dGamma[j].col(0) * e_w + step.dGamma[j].col(1);
      }
    }
    if constexpr (kDerivatives != Derivatives::kNone) z = step.plant.Phi * z;
    x = step.plant.Phi * x + step.plant.Gamma.col(0) * e_w + step.plant.Gamma.col(1);
  };
  advance(steps[segment.pre_step_index], segment.pre_e_w_V);
  SamplePrediction out;
  const std::size_t n_samples = segment.size();
  for (std::size_t n = 0; n < n_samples; ++n) {
    out.current_A = x(0);
    out.voltage_V = R1 * x(0) + x(1);
    if constexpr (kDerivatives == Derivatives::kAll) {
      for (int j = 0; j < p; ++j) {
        out.current_d_theta[j] = S[j](0);
        out.voltage_d_theta[j] = R1 * S[j](0) + S[j](1);
      }
      out.voltage_d_theta[0] += R1 * x(0);  // u_hat's own R_1
    }
    if constexpr (kDerivatives != Derivatives::kNone) {
      out.current_d_i0 = z(0);
      out.voltage_d_i0 = R1 * z(0) + z(1);
    }
    sink(n, out);
    if (n + 1 < n_samples) advance(steps[segment.StepIndex(n)], segment.e_w_V[n]);
  }
}

// Arc: x = i, u_hat = E_ac + R_arc i, theta = (R_arc, E_ac).
template <Derivatives kDerivatives, typename Sink>
void RunArcRecursion(const CircuitModel& model,
                     const DiscretePhaseSensitivity* steps,
                     const IdentificationSegment& segment, double i0_A,
                     Sink&& sink) {
  const double R_arc = model.arc.R_arc_ohm;
  const double E_ac = model.arc.E_ac_V;
  double x = i0_A, S0 = 0, S1 = 0, z = 1;
  const auto advance = [&](const DiscretePhaseSensitivity& step, double e_w) {
    const double a = step.plant.Phi(0, 0);
    if constexpr (kDerivatives == Derivatives::kAll) {
      S0 = step.dPhi[0](0, 0) * x + a * S0 + step.dGamma[0](0, 0) * e_w +
           step.dGamma[0](0, 1);
      S1 = step.dPhi[1](0, 0) * x + a * S1 + step.dGamma[1](0, 0) * e_w +
           step.dGamma[1](0, 1);
    }
    if constexpr (kDerivatives != Derivatives::kNone) z = a * z;
    x = a * x + step.plant.Gamma(0, 0) * e_w + step.plant.Gamma(0, 1);
  };
  advance(steps[segment.pre_step_index], segment.pre_e_w_V);
  SamplePrediction out;
  const std::size_t n_samples = segment.size();
  for (std::size_t n = 0; n < n_samples; ++n) {
    out.current_A = x;
    out.voltage_V = E_ac + R_arc * x;
    if constexpr (kDerivatives == Derivatives::kAll) {
      out.current_d_theta[0] = S0;
      out.current_d_theta[1] = S1;
      out.voltage_d_theta[0] = R_arc * (x + S0);  // u_hat's own R_arc
      out.voltage_d_theta[1] = E_ac + R_arc * S1;  // u_hat's own E_ac
    }
    if constexpr (kDerivatives != Derivatives::kNone) {
      out.current_d_i0 = z;
      out.voltage_d_i0 = R_arc * z;
    }
    sink(n, out);
    if (n + 1 < n_samples) advance(steps[segment.StepIndex(n)], segment.e_w_V[n]);
  }
}

// Calls sink(n, const SamplePrediction&) for n = 0..size()-1.
template <Derivatives kDerivatives, typename Sink>
void RunSegmentRecursion(const CircuitModel& model, Phase phase,
                         const DiscretePhaseSensitivity* steps,
                         const IdentificationSegment& segment, double i0_A,
                         Sink&& sink) {
  if (phase == Phase::kShortCircuit) {
    RunShortCircuitRecursion<kDerivatives>(model, steps, segment, i0_A, sink);
  } else {
    RunArcRecursion<kDerivatives>(model, steps, segment, i0_A, sink);
  }
}

}  // namespace gmaw::ident_internal
