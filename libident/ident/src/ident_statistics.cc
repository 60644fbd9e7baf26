#include "ident_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Dense>

#include "gmaw/core/number_text.h"
#include "ident_segment_recursion.h"
#include "ident_start.h"

namespace gmaw::ident_internal {
namespace {

// The two-sided 95 % and 99 % points of the standard normal: with
// thousands of samples per phase the t distribution is the normal.
constexpr double kZ95 = 1.959963984540054;
constexpr double kZ99 = 2.5758293035489004;
// Eigenvalues of the scaled information matrix below this fraction of the
// largest leave the parameters undetermined (rounding level of doubles
// after the Schur complement's cancellation).
constexpr double kSingularEigenvalue = 1e-13;
// ln(theta) this close to a bound's logarithm is on the bound.
constexpr double kAtBound = 1e-6;
// E_W that never departs from its mean by more than this (relative to the
// mean, or in volts for a mean under 1 V) is constant: there is no
// cross-correlation to speak of.
constexpr double kConstantInput = 1e-9;

void Covariance(const PhaseModel& model, const FitPoint& point,
                PhaseIdentification* result) {
  const int p = model.parameter_count();
  const auto& segments = model.data().segments;
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(p, p);
  double sum_r2 = 0, sum_psi2 = 0, sum_dpsi = 0;
  std::size_t rows_total = 0;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    // Usually remembered from the fit's last Jacobian, at the optimum.
    const SegmentGram& gram = model.Gram(k, point.initial_currents_A[k], point.weights,
                                         point.huber_delta, false);
    // The initial current eliminated: S_k = G_tt - G_tz G_zt / G_zz.
    S += gram.G.topLeftCorner(p, p);
    const double zz = gram.G(p, p);
    if (point.initial_currents_free && zz > 0) {
      const Eigen::VectorXd b = gram.G.block(0, p, p, 1);
      S -= b * b.transpose() / zz;
    }
    sum_r2 += gram.G(p + 1, p + 1);
    sum_psi2 += gram.psi_sum2;
    sum_dpsi += gram.dpsi_sum;
    rows_total += gram.rows;
  }
  const std::size_t nuisance = point.initial_currents_free ? segments.size() : 0;
  const double dof = static_cast<double>(rows_total) - p - static_cast<double>(nuisance);
  double s2 = sum_r2 / std::max(1.0, dof);
  if (point.huber_delta > 0 && sum_dpsi > 0) {
    const double mean_dpsi = sum_dpsi / static_cast<double>(rows_total);
    s2 = sum_psi2 / std::max(1.0, dof) / (mean_dpsi * mean_dpsi);
  }

  const Eigen::VectorXd d = S.diagonal().cwiseMax(0.0).cwiseSqrt();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Constant(p, p, std::numeric_limits<double>::quiet_NaN());
  if ((d.array() > 0).all()) {
    const Eigen::MatrixXd scaled = d.asDiagonal().inverse() * S * d.asDiagonal().inverse();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled);
    const Eigen::VectorXd lambda = eigen.eigenvalues();
    if (lambda.minCoeff() > kSingularEigenvalue * lambda.maxCoeff()) {
      const Eigen::MatrixXd inverse = eigen.eigenvectors() *
                                      lambda.cwiseInverse().asDiagonal() *
                                      eigen.eigenvectors().transpose();
      cov = s2 * d.asDiagonal().inverse() * inverse * d.asDiagonal().inverse();
    }
  }
  result->correlation.resize(p, p);
  for (int a = 0; a < p; ++a) {
    for (int b = 0; b < p; ++b) {
      result->correlation(a, b) = cov(a, b) / std::sqrt(cov(a, a) * cov(b, b));
    }
  }
  const std::array<double, kMaxPhaseParameters> theta = model.theta();
  const ParameterBounds bounds = LocalBounds(model.phase());
  result->parameters.clear();
  for (int j = 0; j < p; ++j) {
    ParameterEstimate estimate;
    estimate.name = PhaseParameterName(model.phase(), j);
    estimate.value = theta[j];
    const double sd = std::sqrt(cov(j, j));
    estimate.relative_std_error = sd;
    estimate.std_error = theta[j] * sd;
    estimate.ci95_low = theta[j] * std::exp(-kZ95 * sd);
    estimate.ci95_high = theta[j] * std::exp(kZ95 * sd);
    const double log_value = std::log(theta[j]);
    estimate.at_bound = log_value - std::log(bounds.lower[j]) < kAtBound ||
                        std::log(bounds.upper[j]) - log_value < kAtBound;
    result->parameters.push_back(estimate);
  }
}

}  // namespace

void ComputeFit(const PhaseModel& model, const FitPoint& point,
                const IdentificationOptions& options,
                PhaseIdentification* result) {
  const int p = model.parameter_count();
  const IdentificationData& data = model.data();
  FitStatistics& fit = result->fit;
  fit.segments = data.segments.size();
  fit.current_min_A = std::numeric_limits<double>::infinity();
  fit.current_max_A = -std::numeric_limits<double>::infinity();

  double sum_i = 0, sum_ii = 0, sse_i = 0, sse_u = 0, duration_s = 0;
  std::size_t n_i = 0, n_u = 0;
  const int max_lag = options.max_lag;
  std::vector<double> auto_num(static_cast<std::size_t>(max_lag) + 1, 0.0);
  std::vector<double> cross_num(static_cast<std::size_t>(max_lag) + 1, 0.0);
  std::vector<double> bias_num(static_cast<std::size_t>(max_lag) + 1, 0.0);
  // E_W's mean and spread over the used samples first (two passes: one
  // pass would leave rounding where E_W is constant).
  double ew_sum = 0;
  std::size_t ew_n = 0;
  for (const IdentificationSegment& segment : data.segments) {
    for (std::size_t n = 0; n < segment.size(); ++n) {
      if (!(segment.use[n] & kUseCurrent)) continue;
      ew_sum += segment.e_w_V[n];
      ++ew_n;
    }
  }
  const double ew_mean = ew_n ? ew_sum / static_cast<double>(ew_n) : 0.0;
  double ew_spread = 0;
  for (const IdentificationSegment& segment : data.segments) {
    for (std::size_t n = 0; n < segment.size(); ++n) {
      if (segment.use[n] & kUseCurrent) ew_spread = std::max(ew_spread, std::abs(segment.e_w_V[n] - ew_mean));
    }
  }
  result->residuals.input_constant =
      ew_spread <= kConstantInput * std::max(1.0, std::abs(ew_mean));

  std::vector<double> e, z, u;
  double sum_uu = 0;
  for (std::size_t k = 0; k < data.segments.size(); ++k) {
    const IdentificationSegment& segment = data.segments[k];
    for (std::size_t n = 0; n + 1 < segment.size(); ++n) duration_s += data.steps_s[segment.StepIndex(n)];
    duration_s += data.steps_s[segment.pre_step_index];
    const std::size_t size = segment.size();
    // e and z are zero where the current is not used, so that the lagged
    // sums below are plain dot products (Eigen's, vectorised).
    e.assign(size, 0.0);
    z.assign(size, 0.0);
    const auto sink = [&](std::size_t n, const SamplePrediction& s) {
      if (segment.use[n] & kUseCurrent) {
        const double i = segment.i_w_A[n];
        e[n] = s.current_A - i;
        if (point.initial_currents_free) z[n] = s.current_d_i0;
        sse_i += e[n] * e[n];
        sum_i += i;
        sum_ii += i * i;
        fit.current_min_A = std::min(fit.current_min_A, i);
        fit.current_max_A = std::max(fit.current_max_A, i);
        ++n_i;
      }
      if (segment.use[n] & kUseVoltage) {
        const double eu = s.voltage_V - segment.u_arc_V[n];
        sse_u += eu * eu;
        ++n_u;
      }
    };
    // The initial current's derivative only, for z: the parameters' are
    // not needed here.
    RunSegmentRecursion<Derivatives::kInitialCurrent>(model.model(), model.phase(),
                                                      model.steps().data(), segment,
                                                      point.initial_currents_A[k], sink);
    const Eigen::Map<const Eigen::VectorXd> ev(e.data(), static_cast<Eigen::Index>(size));
    const Eigen::Map<const Eigen::VectorXd> zv(z.data(), static_cast<Eigen::Index>(size));
    // The initial current fitted to the segment takes its direction z out
    // of the residuals, E[e_n e_m] = -sigma^2 z_n z_m / z^T z: the expected
    // autocorrelation of white noise is then not 0 but
    //   b(k) = -sum_seg (sum_n z_n z_n+k / z^T z) / (N - m),
    // about -1 / (segment length), a third of the 99 % band for 2.5-ms
    // short circuits at 100 kHz. It is taken out before the test.
    const double zz = zv.squaredNorm();
    for (int lag = 1; lag <= max_lag && static_cast<std::size_t>(lag) < size; ++lag) {
      const Eigen::Index length = static_cast<Eigen::Index>(size) - lag;
      auto_num[static_cast<std::size_t>(lag)] += ev.head(length).dot(ev.tail(length));
      if (zz > 0) {
        bias_num[static_cast<std::size_t>(lag)] -= zv.head(length).dot(zv.tail(length)) / zz;
      }
    }
    if (!result->residuals.input_constant) {
      u.resize(size);
      for (std::size_t n = 0; n < size; ++n) u[n] = segment.e_w_V[n] - ew_mean;
      const Eigen::Map<const Eigen::VectorXd> uv(u.data(), static_cast<Eigen::Index>(size));
      for (int lag = 0; lag <= max_lag && static_cast<std::size_t>(lag) < size; ++lag) {
        const Eigen::Index length = static_cast<Eigen::Index>(size) - lag;
        cross_num[static_cast<std::size_t>(lag)] += ev.tail(length).dot(uv.head(length));
      }
      for (std::size_t n = 0; n < size; ++n) {
        if (segment.use[n] & kUseCurrent) sum_uu += u[n] * u[n];
      }
    }
  }
  const double sum_ee = sse_i;
  fit.samples = n_i;
  fit.voltage_samples = n_u;
  fit.mean_segment_duration_s = fit.segments ? duration_s / static_cast<double>(fit.segments) : 0.0;
  fit.mse_current_A2 = n_i ? sse_i / static_cast<double>(n_i) : 0.0;
  fit.current_mean_A = n_i ? sum_i / static_cast<double>(n_i) : 0.0;
  fit.mse_voltage_V2 = n_u ? sse_u / static_cast<double>(n_u) : 0.0;
  const double spread = sum_ii - (n_i ? sum_i * sum_i / static_cast<double>(n_i) : 0.0);
  fit.nrmse_current_pct = spread > 0 ? 100.0 * std::sqrt(sse_i / spread) : 0.0;
  fit.fit_current_pct = 100.0 - fit.nrmse_current_pct;
  const double nuisance = point.initial_currents_free ? static_cast<double>(fit.segments) : 0.0;
  const bool voltage_fitted = point.weights.voltage > 0;
  // With both outputs fitted the degrees of freedom taken by the
  // parameters are shared between them in proportion to their samples.
  const double share_i = voltage_fitted ? static_cast<double>(n_i) / static_cast<double>(n_i + n_u) : 1.0;
  const double taken = p + nuisance;
  fit.noise_variance_current_A2 = sse_i / std::max(1.0, static_cast<double>(n_i) - share_i * taken);
  fit.noise_variance_voltage_V2 =
      voltage_fitted ? sse_u / std::max(1.0, static_cast<double>(n_u) - (1.0 - share_i) * taken)
                     : fit.mse_voltage_V2;

  ResidualCorrelation& rc = result->residuals;
  rc.band99 = n_i ? kZ99 / std::sqrt(static_cast<double>(n_i)) : 0.0;
  rc.autocorrelation.clear();
  rc.autocorrelation_white_mean.clear();
  rc.autocorrelation_outside = 0;
  const double free_residuals = static_cast<double>(n_i) - nuisance;
  for (int lag = 1; lag <= max_lag; ++lag) {
    const auto l = static_cast<std::size_t>(lag);
    const double bias = free_residuals > 0 ? bias_num[l] / free_residuals : 0.0;
    // r(k) itself, |r| <= 1 (Cauchy-Schwarz); white noise's expected
    // value b(k) is taken out only for the test, never from r.
    const double value = sum_ee > 0 ? auto_num[l] / sum_ee : 0.0;
    rc.autocorrelation.push_back(value);
    rc.autocorrelation_white_mean.push_back(bias);
    rc.autocorrelation_outside += std::abs(value - bias) > rc.band99;
  }
  rc.white = rc.autocorrelation_outside <= 1;
  rc.input_cross_correlation.clear();
  rc.input_cross_correlation_outside = 0;
  if (!rc.input_constant && sum_ee > 0 && sum_uu > 0) {
    for (int lag = 0; lag <= max_lag; ++lag) {
      const double value = cross_num[static_cast<std::size_t>(lag)] / std::sqrt(sum_ee * sum_uu);
      rc.input_cross_correlation.push_back(value);
      rc.input_cross_correlation_outside += std::abs(value) > rc.band99;
    }
  }
}

namespace {

std::string Percent(double fraction) { return FormatDouble("%.2g", 100.0 * fraction); }

// What would determine a poorly determined parameter of this phase, from
// what the data show.
std::string Remedy(const PhaseIdentification& result) {
  const FitStatistics& fit = result.fit;
  if (result.phase == Phase::kShortCircuit) {
    // C's voltage after a mean short circuit, from the current it carried
    // (whatever R2), against the bridge's own drop: when it is small, R2
    // and C barely show in the current.
    const double T = fit.mean_segment_duration_s;
    const double v_c = fit.current_mean_A * T / result.parameters[2].value;
    const double v_R1 = result.parameters[0].value * fit.current_mean_A;
    if (v_c < 0.5 * v_R1) {
      return "Over a mean short circuit of " + FormatDouble("%.3g", T * 1e3) +
             " ms the capacitor charges to only about " + FormatDouble("%.2g", v_c) +
             " V, beside " + FormatDouble("%.2g", v_R1) +
             " V across R1, so C and the current R2 draws from it barely show in the "
             "current. Longer short circuits would determine R2 and C; an E_W "
             "excitation adds little, as C charges about as far whatever E_W does.";
    }
    return "More short circuits (a longer log), or an E_W excitation during them (a "
           "PRBS or multisine; gmaw-sim can make such a log), would determine it.";
  }
  return "The arcs' current spans only " + FormatDouble("%.0f", fit.current_min_A) + " to " +
         FormatDouble("%.0f", fit.current_max_A) +
         " A, which fixes the arc's line u = E_ac + R_arc i best near its middle. Arcs "
         "over a wider current range (a log at another E_W or wire feed, given together "
         "with this one), or an E_W excitation during the arcs, would determine it.";
}

const char* Meaning(const std::string& name) {
  if (name == "R1_ohm") return "the liquid bridge's resistance";
  if (name == "R2_ohm") return "the resistance across the bridge's capacitance";
  if (name == "C_F") return "the bridge's capacitance";
  if (name == "R_arc_ohm") return "the arc's resistance R_rea + R_reg";
  return "the arc's constant voltage";
}

}  // namespace

void ComputeStatistics(const PhaseModel& model, const FitPoint& point,
                       const IdentificationOptions& options,
                       PhaseIdentification* result) {
  Covariance(model, point, result);
  ComputeFit(model, point, options, result);
  result->initial_currents_A = point.initial_currents_A;
}

std::vector<std::string> IdentificationWarnings(
    const PhaseIdentification& result, const IdentificationOptions& options) {
  std::vector<std::string> warnings;
  const std::string phase = PhaseName(result.phase);
  // The experiment that would help is said once per phase, in full.
  bool remedy_given = false;
  const auto remedy = [&] {
    if (remedy_given) return std::string("The same experiment would settle it.");
    remedy_given = true;
    return Remedy(result);
  };
  for (const ParameterEstimate& estimate : result.parameters) {
    const std::string head = estimate.name + " (" + Meaning(estimate.name) + ")";
    if (estimate.at_bound) {
      // No experiment settles a value the data push out of the physical
      // range: that points at the data or the known values (the verdict).
      warnings.push_back(head + " ran to the edge of its physical range (" +
                         FormatDouble("%.3g", estimate.value) +
                         "): no value inside it fits these logs better, and the value is "
                         "no estimate; a bound reached points at the logs or the known "
                         "values (units, a channel's sign) rather than at the experiment.");
    } else if (std::isnan(estimate.relative_std_error)) {
      warnings.push_back(head + " is not determined by these logs at all. " +
                         remedy());
    } else if (estimate.relative_std_error > options.max_relative_std_error) {
      warnings.push_back(head + " is poorly determined: +/-" +
                         Percent(estimate.relative_std_error) +
                         " % at one standard error. " + remedy());
    }
  }
  const auto p = static_cast<Eigen::Index>(result.parameters.size());
  for (Eigen::Index a = 0; a < p; ++a) {
    for (Eigen::Index b = a + 1; b < p; ++b) {
      const double r = result.correlation(a, b);
      if (!(std::abs(r) > options.max_abs_correlation)) continue;
      const ParameterEstimate& first = result.parameters[static_cast<std::size_t>(a)];
      const ParameterEstimate& second = result.parameters[static_cast<std::size_t>(b)];
      // A parameter on its bound has its own warning; its correlations
      // there are artefacts of the bound.
      if (first.at_bound || second.at_bound) continue;
      const std::string pair = first.name + " and " + second.name +
                               " are correlated (r = " + FormatDouble("%.3f", r) + ")";
      // Both well inside the threshold: a fact about the experiment rather
      // than a flaw of this model.
      const double harmless = options.max_relative_std_error / 5.0;
      if (first.relative_std_error < harmless && second.relative_std_error < harmless) {
        warnings.push_back(pair + ", yet each is determined to within " +
                           Percent(first.relative_std_error) + " % and " +
                           Percent(second.relative_std_error) +
                           " %: each is well determined, but the two are not independent "
                           "findings about the process. " + remedy());
      } else {
        warnings.push_back(pair + ": these " + phase + "s determine a combination of "
                           "the two rather than each. " + remedy());
      }
    }
  }
  const ResidualCorrelation& rc = result.residuals;
  if (!rc.white) {
    double largest = 0;
    for (const double value : rc.autocorrelation) largest = std::max(largest, std::abs(value));
    warnings.push_back(
        "The current's residuals in the " + phase + " are correlated in time: " +
        std::to_string(rc.autocorrelation_outside) + " of " +
        std::to_string(rc.autocorrelation.size()) +
        " lags lie outside the 99 % band of white noise (largest |r| = " +
        FormatDouble("%.3f", largest) +
        "). The model leaves part of the current's dynamics unexplained, or "
        "the transducer's noise is filtered, so the intervals are likely too "
        "narrow.");
  }
  if (rc.input_cross_correlation_outside > 1) {
    warnings.push_back(
        "The current's residuals in the " + phase + " are correlated with E_W (" +
        std::to_string(rc.input_cross_correlation_outside) + " of " +
        std::to_string(rc.input_cross_correlation.size()) +
        " lags outside the 99 % band): part of the circuit's response to the "
        "source voltage is not explained by the model.");
  }
  const IdentificationExclusions& ex = result.exclusions;
  if (ex.samples_current_full_scale > 0) {
    warnings.push_back(
        std::to_string(ex.samples_current_full_scale) + " current samples of the " +
        phase + " are at the ADC's full scale and were left out: the current "
        "transducer's range is exceeded there.");
  }
  return warnings;
}

}  // namespace gmaw::ident_internal
