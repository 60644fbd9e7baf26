#pragma once
// Identification of one phase of the switched circuit from all of that
// phase's segments in one or more weld logs: the paper's Problem 1,
//
//   theta_hat = arg min_theta  J_N(theta),
//   J_N(theta) = 1/N sum_t ( i_hat(t, theta) - i(t) )^2,
//
// with i_hat the model simulated from E_W (identification_segment.h), as a
// grey-box output-error fit. theta = (R_1, R_2, C) for the short circuit,
// (R_arc, E_ac) for the arc; L and R_L are known.
//
// How:
// 1. Start: a linear equation-error fit of the same model. Integrating the
//    circuit's equations twice from a segment's first used sample t_a
//    gives, exactly and without derivatives of the noisy current,
//      arc:   Y = R_arc int i + E_ac (t - t_a) + alpha_k,
//             Y = int E_W - L i - R_L int i
//      short: Y = tau (L i + R_L int i - int E_W) + tau R_1 int i
//                 + (R_1 + R_2) iint i + alpha_k + beta_k (t - t_a),
//             Y = iint E_W - R_L iint i - L int i,   tau = R_2 C
//    linear in (R_arc, E_ac) and in (tau, tau R_1, R_1 + R_2), with alpha_k,
//    beta_k per segment standing for the unknown state at t_a. For the short
//    circuit a second start comes from the capacitor's response expanded
//    for short circuits short beside R2 C (v_c ~ K int i - K^2 G2 iint i,
//    K = 1/C, G2 = 1/R2), where the first one loses tau to the noise; the
//    start with the lower output-error cost is kept.
// 2. Optional (options.global_search): NLopt's CRS2 within physical bounds
//    on ln(theta), on at most 24 segments, each segment's initial current
//    solved in closed form (the prediction is affine in it).
// 3. Output-error refinement with Ceres (Levenberg-Marquardt, one thread):
//    one residual block per segment whose parameter blocks are theta and
//    the segment's initial current; DENSE_SCHUR eliminates the initial
//    currents. Derivatives exact (identification_sensitivity.h). Each
//    block hands Ceres its rows compressed to the Cholesky factor R of
//    [J r]^T [J r] (p + 2 rows, the same step, gradient and cost as the
//    hundreds of rows it stands for). Ceres moves ln(theta), except the
//    short circuit's R2, moved as its conductance 1/R2 (the current through
//    R2 is linear in it); the short circuit is kept to its physical box,
//    and a parameter that reaches a bound is held there while its gradient
//    points out of the box. The fit has converged when a step lowers the
//    sum of squares by less than options.converged_cost_change noise
//    variances.
// 4. Uncertainty: with J the Jacobian at the optimum, the initial currents
//    eliminated segment by segment (Schur complement S of the nuisance),
//      Cov(ln theta) = s^2 S^-1,   s^2 = sum r^2 / (N - p - m)
//    (m free initial currents). Huber's loss uses Huber's sandwich factor
//    sum psi^2 / (N - p - m) / (mean psi')^2 in place of s^2. The 95 %
//    interval is exp(ln theta +/- 1.96 sd), always positive; std_error is
//    theta sd (first order).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gmaw/model/circuit_model.h"
#include "gmaw/ident/identification_options.h"
#include "gmaw/ident/identification_segment.h"

namespace gmaw {

struct ParameterEstimate {
  std::string name;  // "R1_ohm", ...
  double value = 0;
  // NaN when the data do not determine the parameter at all (singular
  // information matrix).
  double std_error = 0;
  double relative_std_error = 0;  // sd of ln(theta)
  double ci95_low = 0;
  double ci95_high = 0;
  bool at_bound = false;  // the optimum lies on the search range's edge
};

struct FitStatistics {
  std::size_t segments = 0;
  std::size_t samples = 0;          // current samples in the criterion
  std::size_t voltage_samples = 0;  // joint-voltage samples compared
  double mean_segment_duration_s = 0;
  double current_min_A = 0;  // range of the measured current used
  double current_max_A = 0;
  double current_mean_A = 0;
  double mse_current_A2 = 0;  // 1/N sum (i_hat - i)^2
  double mse_voltage_V2 = 0;  // 1/N sum (u_hat - u_arc)^2
  // 100 ||i_hat - i|| / ||i - mean(i)||, and the fit 100 - nrmse.
  double nrmse_current_pct = 0;
  double fit_current_pct = 0;
  // The noise variances estimated with the degrees of freedom taken out:
  // sum r^2 / (N - p - m).
  double noise_variance_current_A2 = 0;
  double noise_variance_voltage_V2 = 0;
};

// Residual whiteness and residual-input independence (Ljung, ch. 16),
// computed within segments only.
struct ResidualCorrelation {
  // r(k) = sum e[n] e[n+k] / sum e[n]^2, k = 1..max_lag (sums within
  // segments), so |r(k)| <= 1.
  std::vector<double> autocorrelation;
  // b(k): the mean of r(k) for white noise once each segment's initial
  // current is fitted (about -1 / segment length). The test is on
  // r(k) - b(k).
  std::vector<double> autocorrelation_white_mean;
  // The 99 % band of a white sequence about b(k): +/- 2.576 / sqrt(N).
  double band99 = 0;
  int autocorrelation_outside = 0;
  // White: at most one lag outside the band (a white sequence has two or
  // more of 20 outside with probability 1.7 %).
  bool white = true;
  // r_eu(k) = sum e[n] (E_W[n-k] - mean) / sqrt(sum e^2 sum (E_W - mean)^2),
  // k = 0..max_lag; empty when E_W is constant (open loop).
  std::vector<double> input_cross_correlation;
  int input_cross_correlation_outside = 0;
  bool input_constant = false;
};

// What the residuals of the current say the model misses, from their
// statistics alone (ident_diagnosis.h for the rules): where in frequency
// the misfit lies, how it depends on the time since the phase's onset,
// and whether the current follows E_W some samples late.
struct ResidualSpectrum {
  // Welch's estimate: Hann windows of kSpectrumWindow samples wholly
  // inside the used samples of a segment, not overlapping, averaged. The
  // bins k = 0..window/2 at k / (window step); ratio = the bin's power
  // over the flat level white noise of the same power would give (1 for
  // white residuals).
  std::size_t windows = 0;
  std::vector<double> frequency_Hz;
  std::vector<double> ratio;
  double low_band_Hz = 0;   // the low band is below this
  double high_band_Hz = 0;  // the high band is above this
  double low_fraction = 0;  // of the residual power in the low band
  double high_fraction = 0;
  double low_fraction_white = 0;  // the same for white residuals
  double high_fraction_white = 0;
  double peak_frequency_Hz = 0;  // of the largest ratio
  double peak_ratio = 0;
  bool low_frequency_misfit = false;
  bool high_frequency_misfit = false;  // a peak outside the low band
};

struct ResidualTimeInPhase {
  // Per bin of tau = n / segment length (kTimeBins bins of [0, 1)): the
  // mean residual and its rms over every segment.
  std::vector<double> bin_mean_A;
  std::vector<double> bin_rms_A;
  // Each segment's least-squares slope of e and of e^2 on tau; their
  // t statistics across segments (segments are independent where the
  // samples within one are not).
  double mean_slope_A = 0;      // mean over segments of d e / d tau
  double mean_trend_t = 0;
  double square_slope_A2 = 0;   // of d e^2 / d tau
  double square_trend_t = 0;
  bool drift = false;           // the mean residual moves along the phase
  bool growing = false;         // the misfit's size changes along the phase
};

struct ResidualDelay {
  // The sum of squares with E_W delayed by d samples, d = 0..max (theta
  // as fitted, each segment's initial current refitted); empty when E_W
  // is constant.
  std::vector<double> sum_squares_A2;
  int best_samples = 0;
  double lr_statistic = 0;  // N ln(S(0) / S(best))
  bool significant = false;
};

struct ResidualDiagnosis {
  ResidualSpectrum spectrum;
  ResidualTimeInPhase time_in_phase;
  ResidualDelay delay;
};

enum class IdentificationTermination {
  kConverged,
  kNoConvergence,   // Ceres ran out of iterations or time
  kTooFewSegments,
  kFailure,         // Ceres failed (numerical failure)
};
// "converged", "no_convergence", "too_few_segments", "failure".
const char* TerminationName(IdentificationTermination termination);

struct PhaseIdentificationSummary {
  IdentificationTermination termination = IdentificationTermination::kFailure;
  std::string message;  // Ceres' own message, or the reason
  int iterations = 0;
  double initial_cost = 0;  // Ceres' 1/2 sum r^2 at the start
  double final_cost = 0;
  double solve_time_s = 0;
  std::array<double, kMaxPhaseParameters> equation_error_start{};
  bool global_search = false;
  std::array<double, kMaxPhaseParameters> global_start{};
  bool IsUsable() const {
    return termination == IdentificationTermination::kConverged;
  }
};

struct PhaseIdentification {
  Phase phase = Phase::kArc;
  std::vector<ParameterEstimate> parameters;  // in theta's order
  Eigen::MatrixXd correlation;                // of ln(theta)
  FitStatistics fit;
  ResidualCorrelation residuals;  // of the current
  ResidualDiagnosis diagnosis;    // of the current's residuals
  IdentificationExclusions exclusions;
  std::vector<double> initial_currents_A;  // per segment
  std::vector<std::string> warnings;
  PhaseIdentificationSummary summary;

  // theta as estimated (PhaseParameters order).
  std::array<double, kMaxPhaseParameters> theta() const;
};

// Identifies data.phase. Returns with summary.termination saying whether
// the result is usable (too few segments, no convergence); throws
// std::invalid_argument for invalid options or known values.
PhaseIdentification IdentifyPhase(const IdentificationData& data,
                                  const SourceParameters& known,
                                  const IdentificationOptions& options);

}  // namespace gmaw
