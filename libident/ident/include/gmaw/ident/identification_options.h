#pragma once
// How gmaw-ident fits the switched circuit (circuit_model.h) to weld logs:
// the choices of the paper's Problem 1 and of its refinements, in one
// struct with the validity check Ceres' own option structs have.

#include <cstddef>
#include <functional>
#include <string>

#include "gmaw/log/phase_segmentation.h"

namespace gmaw {

// Which outputs the criterion compares with the log.
enum class FitOutputs {
  // J = 1/N sum (i_hat - i)^2: the paper's criterion (the default).
  kCurrent,
  // Maximum likelihood for current and joint voltage together: each output
  // weighted by the inverse of its noise variance, the variances estimated
  // from the residuals and the fit repeated with them.
  kCurrentAndVoltage,
};

enum class ResidualLoss {
  kSquared,  // least squares
  // Huber's loss per sample, rho(r) = r^2 for |r| <= delta and
  // 2 delta |r| - delta^2 beyond, with delta = 1.345 sigma (95 % efficiency
  // at Gaussian noise) and sigma from the median absolute deviation of the
  // least-squares residuals: a current spike counts linearly, not squared.
  kHuber,
};

enum class InitialCurrent {
  // Each segment's initial current is a nuisance parameter estimated with
  // the phase's parameters (the measured sample carries its noise into
  // the whole simulated segment otherwise).
  kEstimated,
  // The measured current at the segment's first sample, held fixed.
  kMeasured,
};

struct IdentificationOptions {
  SegmentationOptions segmentation;

  FitOutputs outputs = FitOutputs::kCurrent;
  ResidualLoss loss = ResidualLoss::kSquared;
  InitialCurrent initial_current = InitialCurrent::kEstimated;

  // Samples left out of the criterion at the start of each segment (the
  // transient of re-ignition or of the bridge, and the delay of the
  // switching detection) and at its end (the bridge's rupture and the
  // arc's collapse announce themselves before the threshold is crossed).
  // The model is still simulated through them. A sample is left out when
  // it lies less than exclude_after_switch_s after the segment's first
  // sample or less than exclude_before_switch_s before its last; one
  // exactly at the edge stays in.
  double exclude_after_switch_s = 50e-6;
  double exclude_before_switch_s = 20e-6;

  // A phase needs this many usable segments: fewer leave the noise
  // variance, the intervals and the whiteness test resting on one or two
  // droplet transfers.
  std::size_t min_segments = 3;

  // Runs NLopt's CRS2 global search within physical bounds before the
  // local refinement, for logs whose equation-error start is poor.
  bool global_search = false;
  int global_max_evaluations = 3000;

  // Levenberg-Marquardt (Ceres) limits. The fit has converged when an
  // accepted step lowers the sum of squares by less than this many noise
  // variances: near the optimum the sum of squares is SS_min + sigma^2
  // |delta|^2 with delta the distance in standard errors, so the estimate
  // is then within about sqrt(1e-3) = 0.03 standard errors of it (Ceres'
  // function_tolerance, 1e-3 / rows, since its cost is SS / 2 ~ rows
  // sigma^2 / 2). A fixed relative tolerance would either stop short on
  // short logs or crawl for dozens of iterations along the flat valley of
  // an undetermined R2 on long ones.
  int max_iterations = 100;
  double converged_cost_change = 1e-3;
  double parameter_tolerance = 1e-10;

  // Residual autocorrelation and residual-input cross-correlation are
  // reported for lags 1..max_lag (0..max_lag for the cross-correlation).
  int max_lag = 20;

  // Identifiability thresholds for the warnings.
  double max_relative_std_error = 0.25;
  double max_abs_correlation = 0.95;

  // Called with a line of progress ("arc: iteration 3, cost ...") while
  // the fit runs; empty: silent.
  std::function<void(const std::string&)> progress;

  // True if the options can be used; otherwise false with the reason in
  // *error (when error is not null).
  bool IsValid(std::string* error) const;
};

}  // namespace gmaw
