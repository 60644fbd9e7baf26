#pragma once
// Virtual Reference Feedback Tuning (VRFT) of one phase's PID from
// open-loop weld-log data, with no plant model (Campi, Lecchini and
// Savaresi 2002; docs/vrft.md gives the derivation and where this departs
// from the textbook method).
//
// The loop, as the firmware runs it (loop_analysis.h):
//
//   E_W = q^d C(q) (i_ref - i),    q = z^-1, d = computation_delay_samples
//   C(q) = Kp + b_i / (1 - q) + b_d (1 - q) / (1 - a_d q)      (discrete_pid.h)
//        = theta^T beta(q),  theta = (Kp, b_i, b_d),
//          beta = (1, 1/(1 - q), (1 - q)/(1 - a_d q))
//
// linear in theta for a fixed derivative pole a_d (a_d = 0: a PI, theta =
// (Kp, b_i)); a_d is found by a one-dimensional search over a grid.
//
// Reference model: the closed loop of an integrator with the loop's delays,
//
//   T_d(q) = b0 q^(d+1) / D(q),   D(q) = 1 - q + b0 q^(d+1),   T_d(1) = 1,
//
// so 1 - T_d = (1 - q) / D. It carries the computation delay d and the
// plant's relative degree (one sample: the zero-order hold), as it must
// for the ideal controller C* = T_d / (q^d P (1 - T_d)) to be causal, and
// for a first-order plant (the arc) C* is exactly a PI. b0 is the least
// value whose step settles within the phase's band by
// reference_settling_fraction x the spec's settling time (a spec may give
// b0 itself).
//
// Criterion, on the logged levels:
//
//   J_VR(theta) = sum over segments, rows  ( t_k - theta^T phi_k )^2
//   t      = L E_W                    = A_u b0 q^(d+1) (1 - q) / D^2  E_W
//   phi    = L q^d beta (1/T_d - 1) i = A_u q^d (1 - q)^2 beta / D^2  i
//   L      = A_u T_d (1 - T_d)
//
// where A_u(q) whitens E_W (an AR fit over the phase's segments): with
// |L|^2 = |T_d|^2 |1 - T_d|^2 / Phi_u the VRFT optimum approximates the
// model-reference optimum argmin || T(theta) - T_d ||_2 (the standard
// result), and the criterion needs no inverse of T_d (the filters are
// causal). Every filter holds a factor (1 - q) (b_i's as well:
// (1 - T_d)^2 / (1 - q) = (1 - q) / D^2), so the affine parts, the arc's
// E_ac and the short circuit's operating point, vanish exactly.
//
// Segments: every filter starts at rest on the segment's first sample
// (the signals taken relative to it, so a constant past gives no
// transient), and the first n_tr rows of each segment are dropped, n_tr
// the filters' numerator length plus the samples their slowest pole needs
// to decay to transient_tolerance.
//
// Noise: the current's noise enters phi, not t (open loop: E_W is set by
// the source), so least squares on the logged current shrinks theta
// (errors in variables). The default estimator (kOutputError) takes the
// noise out first: an auxiliary model G_aux(q) = B(q) / A(q) of the phase
// (orders 1 to 3) is fitted by output error,
//
//   min over (a, b)  sum over segments s, samples ( i_s - x_s )^2,
//   A(q) x_s = B(q) u_s + c_s,  x_s's initial state and c_s free per segment
//
// (Gauss-Newton with the segments' states and constants projected out,
// started from a refined-instrumental-variables ARX fit), and the
// criterion is minimised with phi built from x = G_aux E_W instead of i:
//
//   theta_OE = argmin sum ( t_k - theta^T phi_k(x) )^2
//
// consistent for any current noise independent of E_W, and as efficient
// as G_aux (for white noise the maximum-likelihood fit: on the paper's arc
// it reaches the Cramer-Rao bound, docs/vrft.md). Its covariance is
// G_aux's output-error sandwich carried to theta (delta method). Beside
// it: instrumental variables (kInstrumentalVariables) with instruments
// zeta = phi computed on x, E[zeta noise] = 0,
//
//   theta_IV = ( Z^T Phi )^-1 Z^T t,
//
// consistent too, with about ten times the variance, its covariance the
// sandwich with the scores summed per segment; and least squares with its
// bias.
//
// Verification from the data alone: the auxiliary model closes the loop,
// T(theta) = q^d C G_aux / (1 + q^d C G_aux): the predicted
// model-reference error || T - T_d ||_2 / || T_d ||_2 over impulse
// responses, the predicted settling time, and the current's response to a
// 1 V step of E_W (disturbance rejection).

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "gmaw/design/control_spec.h"
#include "gmaw/design/phase_onset.h"
#include "gmaw/design/pid_gains.h"
#include "gmaw/design/transfer_function.h"
#include "gmaw/model/circuit_model.h"

namespace gmaw {

// A reference model in q: T_d = numerator / denominator, and
// 1 - T_d = sensitivity / denominator (sensitivity holds the factor
// (1 - q): T_d(1) = 1). Two kinds:
//   integrator:  numerator = b0 q^(d+1), sensitivity = 1 - q,
//                denominator = 1 - q + b0 q^(d+1)
//   slow pole:   numerator = n0 (1 - z_c q) q^(d+1),
//                sensitivity = (1 - q)(1 - p q),
//                denominator = sensitivity + numerator
// The second keeps a slow plant pole p (one the spec's settling time would
// not see die out) out of the disturbance response: 1 - T_d vanishes at
// z = p, so E_W's disturbances reach the current through
// P (1 - T_d) = b q (1 - q) / denominator, without p; for a first-order
// plant b q / (1 - p q) its ideal controller is still a PI, with
// Kp* = n0 z_c / b and b_i* = n0 (1 - z_c) / b, whose zero z_c does not
// cancel p. p is the slowest real pole of the data's auxiliary model.
struct VrftReference {
  std::string kind = "integrator";  // "integrator" | "slow pole"
  std::vector<double> numerator;
  std::vector<double> sensitivity;
  std::vector<double> denominator;
  double b0 = 0;          // integrator
  double slow_pole = 0;   // slow pole: p, n0, z_c
  double n0 = 0;
  double zero = 0;
  double settling_time_s = 0;              // of its step
  double disturbance_settling_time_s = 0;  // of q sensitivity / denominator
  TransferFunction InZ(double sample_time_s) const;
};

VrftReference VrftIntegratorReference(double b0, int computation_delay_samples);
VrftReference VrftSlowPoleReference(double p, double n0, double zero,
                                    int computation_delay_samples);
// The slow-pole reference with the least n0 (the least gain) whose step
// and disturbance response both settle within settling_time_s (band: of
// the step's final value, of the disturbance's peak) and whose poles lie
// within max_pole_radius; the fastest if none settles; empty if no
// candidate keeps its poles within the radius.
std::optional<VrftReference> VrftSlowPoleReferenceFor(double p, double settling_time_s,
                                                      double band, double sample_time_s,
                                                      int computation_delay_samples,
                                                      double max_pole_radius = 1.0);

// One phase segment's samples at the control rate: E_W held over
// [t_k, t_k+1) and the current sampled at t_k.
struct VrftSegment {
  std::vector<double> e_w_V;
  std::vector<double> i_A;
};

enum class VrftEstimator { kOutputError, kInstrumentalVariables, kLeastSquares };
// "output-error" / "instrumental-variables" / "least-squares".
const char* VrftEstimatorName(VrftEstimator estimator);

// The auxiliary model G_aux(q) = B(q) / A(q) of E_W -> i (A i = B E_W + c).
struct VrftAuxiliaryModel {
  int order = 0;
  int delay_samples = 1;  // E_W's first lag in B: the plant's relative degree
  std::vector<double> a;  // A = 1 + a_1 q + ... (a[0] = 1)
  std::vector<double> b;  // B = b_k q^k + ... (b[0..k-1] = 0, k = delay_samples)
  double simulation_rms_A = 0;  // simulation error over the rows it was judged on
  // Of (a_1 .. a_n, b_k .. b_k+n-1), the output-error fit's sandwich.
  Eigen::MatrixXd covariance;
  // c in the log's own levels (A(1) i = B(1) E_W + c at rest): the median
  // over the segments of each one's fitted constant, NaN when not fitted.
  double constant = std::numeric_limits<double>::quiet_NaN();
  TransferFunction InZ(double sample_time_s) const;
};

struct VrftOptions {
  VrftEstimator estimator = VrftEstimator::kOutputError;
  // T_d settles within this fraction of the spec's settling time: the
  // room the achieved loop, which only approximates T_d, may take.
  double reference_settling_fraction = 0.8;
  // b0 of T_d given instead (NaN: from the settling time).
  double reference_b0 = std::numeric_limits<double>::quiet_NaN();
  // "auto": the slow-pole reference when the auxiliary model has a real
  // pole p with p^(t_s / T) > band (it would not die out within the
  // settling time), else the integrator; or either by name.
  std::string reference_kind = "auto";
  // Derivative poles tried (0: the PI); the one whose predicted loop is
  // nearest T_d is taken.
  std::vector<double> derivative_poles = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5,
                                          0.6, 0.7, 0.8, 0.9};
  // The filters' transient that may remain in the rows used, relative to
  // its start.
  double transient_tolerance = 1e-4;
  int input_whitening_order = 4;  // A_u's order (0: no whitening)
  int max_auxiliary_order = 3;    // G_aux's order: 1 to this
  // E_W's delay in G_aux, 1 to this many samples (the plant's relative
  // degree; T_d carries it). 1, the zero-order hold's sample, unless a
  // converter or sensor lag adds more (--vrft-max-delay): on the
  // equivalent circuit's logs the noise makes a longer delay fit better
  // now and then, and T_d then asks for less than the loop can do.
  int max_auxiliary_delay = 1;
  int auxiliary_iterations = 3;   // refined IV passes
  // Gauss-Newton iterations of the auxiliary model's output-error fit
  // from the refined-IV model (0: the refined-IV model as it is).
  int auxiliary_output_error_iterations = 20;
  // Passes of the optimal (refined) instrumental variables (docs/vrft.md)
  // from the basic estimate; 0, the default: the basic estimate. On the
  // paper's arc with 3 A of noise the refinement lowers b_i's spread and
  // not Kp's (docs/vrft.md gives the figures), so it is not the default.
  int instrumental_refinement_iterations = 0;
  // The order of the AR noise model the refinement fits to its equation
  // error (0: white noise assumed).
  int noise_model_order = 4;
  // The phase's auxiliary model, fitted already (FitVrftAuxiliaryModel):
  // used as it is instead of fitted again.
  std::optional<VrftAuxiliaryModel> auxiliary;
  // What a phase change does to this phase's loop, from the data of both
  // phases (VrftPhaseOnset). With it a reference is judged by the
  // predicted loop's settling after a phase change (the model-based
  // path's AnalyseLoop on G_aux); without it, by its step within
  // 0.6 of the settling time.
  std::optional<PhaseOnset> onset;
  // A gain whose relative standard error exceeds this is "not well
  // determined by these logs".
  double determined_relative_error = 0.2;
  // The least-squares estimate whose Kp differs from the IV estimate's by
  // more than this is biased: refused when it is the estimator asked for.
  double least_squares_bias_max = 0.1;

  // Throws std::invalid_argument naming the values unless they make sense.
  void Validate() const;
};

struct VrftPhaseResult {
  Phase phase = Phase::kShortCircuit;
  double sample_time_s = 0;
  int computation_delay_samples = 1;
  double reference_b0 = 0;                 // the integrator reference's b0
  VrftReference reference;
  TransferFunction reference_model;        // T_d in z
  double reference_settling_time_s = 0;    // of T_d's step
  int segments = 0;
  int rows = 0;                            // rows used, all segments
  int transient_rows_per_segment = 0;      // n_tr
  VrftEstimator estimator = VrftEstimator::kOutputError;
  double a_d = 0;
  Eigen::VectorXd theta;         // (Kp, b_i[, b_d]) of the estimator used
  Eigen::MatrixXd covariance;    // of theta
  Eigen::VectorXd theta_least_squares;
  Eigen::VectorXd theta_instrumental;
  // The VRFT criterion on the auxiliary model's simulated current.
  Eigen::VectorXd theta_output_error;
  // The basic instrumental-variables estimate (instruments x = G_aux E_W
  // through the VRFT filters), the refinement's start.
  Eigen::VectorXd theta_basic_instrumental;
  // "refined", or "basic: " and why the refined estimate was not taken
  // (empty: no refinement asked for).
  std::string instrumental_refinement;
  // max over the gains of |refined - basic| / the basic standard error.
  double instrumental_refinement_disagreement = 0;
  // theta_LS / theta_IV - 1 for Kp: the errors-in-variables bias.
  double least_squares_Kp_bias = 0;
  PidGains gains;
  bool gains_valid = false;      // Kp, b_i > 0, b_d >= 0, within kPidGainsRanges
  double Kp_relative_error = 0;  // standard error / value
  double b_i_relative_error = 0;
  bool b_i_determined = true;
  // b_i came out <= 0 and was fixed at Ti = the median phase's duration,
  // Kp (and b_d) estimated again with it.
  bool b_i_fixed = false;
  double vrft_cost = 0;          // J_VR / rows
  VrftAuxiliaryModel auxiliary;
  // From the data alone (G_aux closes the loop):
  bool predicted_stable = false;
  double predicted_model_reference_error = 0;  // || T - T_d || / || T_d ||
  double predicted_settling_time_s = 0;
  double predicted_disturbance_settling_s = 0;  // 1 V step of E_W
  double predicted_disturbance_peak_A = 0;
  // After a phase change (options.onset given; NaN otherwise).
  double predicted_settling_after_switch_s = std::numeric_limits<double>::quiet_NaN();
  std::optional<PhaseOnset> onset;  // the one judged with, from the data
  std::string message;
};

// Throws InputError-free std::invalid_argument on options or data that do
// not allow a design (no rows left, a singular system): the message says
// which.
VrftPhaseResult DesignPhaseVrft(Phase phase, const std::vector<VrftSegment>& segments,
                                const ControlSpec& spec, const VrftOptions& options = {});

// The auxiliary model of one phase from its segments, as DesignPhaseVrft
// fits it (orders and delays of `options`), with its constant. Throws
// std::invalid_argument when no stable model fits.
VrftAuxiliaryModel FitVrftAuxiliaryModel(const std::vector<VrftSegment>& segments,
                                         const VrftOptions& options);

// The E_W that holds a phase's current at i_A, from its auxiliary model,
//   E_eq(i) = (A(1) i - c) / B(1),
// and the E_W that moves it along a ramp of ramp_A_per_s through i_A
// (i(k) = i_A + r k with r = ramp T, E_W(k) = E + s k):
//   E = E_eq(i_A) + (s B'(1) - r A'(1)) / B(1),  s = r A(1) / B(1),
// A'(1) = sum j a_j and B'(1) = sum j b_j (for the arc's b q / (1 - p q),
// E - E_eq = r / b = L ramp). NaN without a constant or when B(1) = 0.
double VrftEquilibriumEw(const VrftAuxiliaryModel& model, double i_A);
double VrftRampEw(const VrftAuxiliaryModel& model, double i_A, double ramp_A_per_s,
                  double sample_time_s);

// A phase change as phase_onset.h has it, from the data's auxiliary
// models of both phases instead of the circuit:
//   short-circuit onset: i_sw = I_floor, E_W carried = E_eq,arc(I_floor)
//     (the arc held at its floor);
//   arc onset: i_sw = I_floor + alpha_sc t_sc, E_W carried = the short
//     circuit's ramp E_W at i_sw, t_sc = short_circuit_s (the logs'
//     median short circuit);
//   d = E_W carried - E_eq,phase(i_sw).
// Empty when a model has no constant or d is not finite.
std::optional<PhaseOnset> VrftPhaseOnset(Phase phase, const VrftAuxiliaryModel& short_circuit,
                                         const VrftAuxiliaryModel& arc, const ControlSpec& spec,
                                         double short_circuit_s);

// The reference model's b0 for a settling time target (see above) and
// its step's settling time; T_d itself.
double VrftReferenceB0(double settling_time_s, double band, double sample_time_s,
                       int computation_delay_samples);
TransferFunction VrftReferenceModel(double b0, double sample_time_s,
                                    int computation_delay_samples);

// The PID gains of theta at a_d and the sample time (Ti = Kp T / b_i;
// N = b_d / (Kp a_d), Td = a_d N T / (1 - a_d); a PI when b_d = 0). Empty
// when theta gives no valid gains (Kp or b_i <= 0, b_d < 0, out of range).
std::optional<PidGains> VrftGains(const Eigen::VectorXd& theta, double a_d,
                                  double sample_time_s);

// The current's response to a 1 V step of E_W in the loop closed by
// `gains` around `plant` (discrete, at the control rate): its peak and the
// time after which it stays within `band` of its peak.
struct DisturbanceResponse {
  double peak_A = 0;
  double settling_time_s = 0;  // +infinity: unstable or not settled
};
DisturbanceResponse StepDisturbanceResponse(const TransferFunction& plant_z,
                                            const PidGains& gains,
                                            int computation_delay_samples,
                                            double band = 0.05);

}  // namespace gmaw
