#include "ident_diagnosis.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "gmaw/core/number_text.h"
#include "ident_segment_recursion.h"

namespace gmaw::ident_internal {
namespace {

// The lowest bins: 0 and 1 (below 1.5 bin widths), where a slow error
// within a segment lands whatever the window.
constexpr int kLowBins = 2;
// The high band: from a quarter of the sample rate.
constexpr int kHighFirstBin = kSpectrumWindow / 4;
// Fewer windows leave each bin's estimate too rough to compare with 1
// (relative sd 1 / sqrt(windows)).
constexpr std::size_t kMinWindows = 20;
// The lowest bin (a window's mean, real: its estimate has relative sd
// sqrt(2 / windows) for white residuals) above the flat level by
// kLowBinZ of those standard deviations and by kLowBinExcess at least.
constexpr double kLowBinZ = 4.0;
constexpr double kLowBinExcess = 0.1;
// A bin three times the flat level: with kMinWindows windows or more its
// estimate is within 25 % of its mean at one standard deviation.
constexpr double kPeakRatio = 3.0;
// |t| = 4: once in 3 10^4 for a trend-free phase (normal, two-sided).
constexpr double kTrendT = 4.0;
// A trend that moves the mean (or the mean square) by half the residual's
// rms (mean square) over a phase: a visible part of the misfit, not a
// significant trifle of very many samples.
constexpr double kTrendSize = 0.5;
// chi^2 with one degree of freedom: the 0.1 % point.
constexpr double kChi2One999 = 10.827566170662733;
// A delay must lower the sum of squares by 0.5 % (with the noise most of
// it, a delay of a few samples gains a few per cent), and its likelihood
// ratio is divided by the residuals' variance inflation 1 + 2 sum r(k)
// (correlated residuals make the plain ratio too large).
constexpr double kDelayGain = 0.005;
constexpr int kMinSegments = 3;

// The segment's residuals e = i_hat - i (0 where the current is not used).
void SegmentResiduals(const PhaseModel& model, const IdentificationSegment& segment,
                      double i0_A, std::vector<double>* e) {
  e->assign(segment.size(), 0.0);
  RunSegmentRecursion<Derivatives::kNone>(
      model.model(), model.phase(), model.steps().data(), segment, i0_A,
      [&](std::size_t n, const SamplePrediction& s) {
        if (segment.use[n] & kUseCurrent) (*e)[n] = s.current_A - segment.i_w_A[n];
      });
}

struct SpectrumSums {
  std::array<double, kSpectrumWindow / 2 + 1> power{};
  std::size_t windows = 0;
};

void AddSpectrum(const IdentificationSegment& segment, const std::vector<double>& e,
                 SpectrumSums* sums) {
  constexpr int W = kSpectrumWindow;
  constexpr int bins = W / 2 + 1;
  static const auto tables = [] {
    struct Tables {
      std::array<double, W> window{};
      std::array<std::array<double, W>, bins> c{}, s{};
    } t;
    for (int n = 0; n < W; ++n) {
      t.window[n] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * (n + 0.5) / W);
      for (int k = 0; k < bins; ++k) {
        const double a = 2.0 * std::numbers::pi * k * n / W;
        t.c[k][n] = std::cos(a);
        t.s[k][n] = std::sin(a);
      }
    }
    return t;
  }();
  std::size_t n = 0;
  const std::size_t size = segment.size();
  while (n + W <= size) {
    // A window wholly inside used samples; else move past the unused one.
    std::size_t unused = W;
    for (std::size_t m = 0; m < static_cast<std::size_t>(W); ++m) {
      if (!(segment.use[n + m] & kUseCurrent)) unused = m;
    }
    if (unused < static_cast<std::size_t>(W)) {
      n += unused + 1;
      continue;
    }
    std::array<double, W> x;
    for (int m = 0; m < W; ++m) x[m] = tables.window[m] * e[n + m];
    for (int k = 0; k < bins; ++k) {
      double re = 0, im = 0;
      for (int m = 0; m < W; ++m) {
        re += tables.c[k][m] * x[m];
        im += tables.s[k][m] * x[m];
      }
      sums->power[k] += re * re + im * im;
    }
    ++sums->windows;
    n += W;
  }
}

ResidualSpectrum FinishSpectrum(const SpectrumSums& sums, double step_s) {
  constexpr int W = kSpectrumWindow;
  constexpr int bins = W / 2 + 1;
  ResidualSpectrum out;
  out.windows = sums.windows;
  // One-sided weights: bins 0 and W/2 are their own mirror images.
  const auto weight = [](int k) { return k == 0 || k == W / 2 ? 1.0 : 2.0; };
  double total = 0, low = 0, high = 0;
  for (int k = 0; k < bins; ++k) {
    total += weight(k) * sums.power[k];
    if (k < kLowBins) low += weight(k) * sums.power[k];
    if (k >= kHighFirstBin) high += weight(k) * sums.power[k];
  }
  double low_white = 0, high_white = 0;
  for (int k = 0; k < bins; ++k) {
    if (k < kLowBins) low_white += weight(k) / W;
    if (k >= kHighFirstBin) high_white += weight(k) / W;
  }
  out.low_fraction_white = low_white;
  out.high_fraction_white = high_white;
  out.low_band_Hz = (kLowBins - 0.5) / (W * step_s);
  out.high_band_Hz = (kHighFirstBin - 0.5) / (W * step_s);
  if (!(total > 0) || step_s <= 0) return out;
  const double flat = total / W;
  for (int k = 0; k < bins; ++k) {
    out.frequency_Hz.push_back(k / (W * step_s));
    out.ratio.push_back(sums.power[k] / flat);
  }
  out.low_fraction = low / total;
  out.high_fraction = high / total;
  const auto peak = std::max_element(out.ratio.begin(), out.ratio.end());
  out.peak_ratio = *peak;
  out.peak_frequency_Hz = out.frequency_Hz[static_cast<std::size_t>(peak - out.ratio.begin())];
  if (out.windows >= kMinWindows) {
    const double sd = std::sqrt(2.0 / static_cast<double>(out.windows));
    out.low_frequency_misfit = out.ratio[0] >= 1.0 + std::max(kLowBinExcess, kLowBinZ * sd);
    double above = 0;
    for (int k = kLowBins; k < bins; ++k) above = std::max(above, out.ratio[k]);
    out.high_frequency_misfit = above >= kPeakRatio;
  }
  return out;
}

// Mean and t statistic (mean over its standard error) of per-segment values.
std::pair<double, double> MeanAndT(const std::vector<double>& values) {
  const double n = static_cast<double>(values.size());
  if (values.size() < static_cast<std::size_t>(kMinSegments)) return {0.0, 0.0};
  double sum = 0;
  for (const double v : values) sum += v;
  const double mean = sum / n;
  double ss = 0;
  for (const double v : values) ss += (v - mean) * (v - mean);
  const double se = std::sqrt(ss / (n - 1.0) / n);
  return {mean, se > 0 ? mean / se : 0.0};
}

}  // namespace

void DiagnoseResiduals(const PhaseModel& model, const FitPoint& point,
                       PhaseIdentification* result) {
  const IdentificationData& data = model.data();
  ResidualDiagnosis& diagnosis = result->diagnosis;
  diagnosis = {};
  if (data.segments.empty()) return;

  SpectrumSums spectrum;
  std::array<double, kTimeBins> bin_sum{}, bin_sum2{};
  std::array<std::size_t, kTimeBins> bin_count{};
  std::vector<double> mean_slopes, square_slopes;
  double sum_e2 = 0;
  std::size_t count = 0;
  std::vector<double> e;
  for (std::size_t k = 0; k < data.segments.size(); ++k) {
    const IdentificationSegment& segment = data.segments[k];
    SegmentResiduals(model, segment, point.initial_currents_A[k], &e);
    AddSpectrum(segment, e, &spectrum);
    const double size = static_cast<double>(segment.size());
    double st = 0, se = 0, se2 = 0, stt = 0, ste = 0, ste2 = 0, m = 0;
    for (std::size_t n = 0; n < segment.size(); ++n) {
      if (!(segment.use[n] & kUseCurrent)) continue;
      const double tau = (static_cast<double>(n) + 0.5) / size;
      const double v = e[n], v2 = v * v;
      const auto b = std::min<std::size_t>(kTimeBins - 1, static_cast<std::size_t>(tau * kTimeBins));
      bin_sum[b] += v;
      bin_sum2[b] += v2;
      ++bin_count[b];
      st += tau;
      se += v;
      se2 += v2;
      stt += tau * tau;
      ste += tau * v;
      ste2 += tau * v2;
      m += 1;
    }
    sum_e2 += se2;
    count += static_cast<std::size_t>(m);
    const double sxx = stt - st * st / std::max(1.0, m);
    if (m >= 3 && sxx > 0) {
      mean_slopes.push_back((ste - st * se / m) / sxx);
      square_slopes.push_back((ste2 - st * se2 / m) / sxx);
    }
  }
  const double step_s = data.steps_s[data.segments.front().StepIndex(0)];
  diagnosis.spectrum = FinishSpectrum(spectrum, step_s);

  ResidualTimeInPhase& time = diagnosis.time_in_phase;
  for (int b = 0; b < kTimeBins; ++b) {
    const double c = static_cast<double>(bin_count[b]);
    time.bin_mean_A.push_back(c > 0 ? bin_sum[b] / c : 0.0);
    time.bin_rms_A.push_back(c > 0 ? std::sqrt(bin_sum2[b] / c) : 0.0);
  }
  const double mean_square = count ? sum_e2 / static_cast<double>(count) : 0.0;
  std::tie(time.mean_slope_A, time.mean_trend_t) = MeanAndT(mean_slopes);
  std::tie(time.square_slope_A2, time.square_trend_t) = MeanAndT(square_slopes);
  time.drift = std::abs(time.mean_trend_t) >= kTrendT &&
               std::abs(time.mean_slope_A) >= kTrendSize * std::sqrt(mean_square);
  time.growing = std::abs(time.square_trend_t) >= kTrendT &&
                 std::abs(time.square_slope_A2) >= kTrendSize * mean_square;

  // The delay: E_W of each segment shifted by d samples, the samples
  // before the segment's first taking the E_W before it.
  ResidualDelay& delay = diagnosis.delay;
  if (result->residuals.input_constant) return;
  const ResidualWeights current_only{1.0, 0.0};
  std::vector<float> shifted;  // as the log keeps E_W
  for (int d = 0; d <= kMaxDelay; ++d) {
    double sum = 0;
    for (const IdentificationSegment& segment : data.segments) {
      if (d == 0) {
        sum += FitInitialCurrent(model, segment, current_only).sum_squares;
        continue;
      }
      shifted.resize(segment.size());
      for (std::size_t n = 0; n < segment.size(); ++n) {
        shifted[n] = n >= static_cast<std::size_t>(d) ? segment.e_w_V[n - static_cast<std::size_t>(d)]
                                                      : segment.pre_e_w_V;
      }
      IdentificationSegment late = segment;
      late.e_w_V = shifted;
      sum += FitInitialCurrent(model, late, current_only).sum_squares;
    }
    delay.sum_squares_A2.push_back(sum);
  }
  const auto best = std::min_element(delay.sum_squares_A2.begin(), delay.sum_squares_A2.end());
  delay.best_samples = static_cast<int>(best - delay.sum_squares_A2.begin());
  const double s0 = delay.sum_squares_A2.front();
  if (*best > 0 && s0 > 0) {
    delay.lr_statistic = static_cast<double>(count) * std::log(s0 / *best);
  }
  double inflation = 1.0;
  for (const double r : result->residuals.autocorrelation) inflation += 2.0 * r;
  inflation = std::max(1.0, inflation);
  delay.significant = delay.best_samples > 0 && *best <= (1.0 - kDelayGain) * s0 &&
                      delay.lr_statistic > kChi2One999 * inflation;
}

std::vector<std::string> DiagnosisWarnings(const PhaseIdentification& result) {
  std::vector<std::string> out;
  const std::string phase = PhaseName(result.phase);
  const ResidualDiagnosis& d = result.diagnosis;
  const ResidualSpectrum& s = d.spectrum;
  if (s.low_frequency_misfit) {
    out.push_back("The misfit in the " + phase + " is at low frequency: " +
                  FormatDouble("%.0f", 100.0 * s.low_fraction) +
                  " % of the residual power lies below " +
                  FormatDouble("%.3g", s.low_band_Hz / 1e3) + " kHz, where white noise would put " +
                  FormatDouble("%.0f", 100.0 * s.low_fraction_white) +
                  " %: likely a slow change the model lacks (a drift within the " + phase + ").");
  }
  if (s.high_frequency_misfit) {
    out.push_back("The misfit in the " + phase + " has a peak at " +
                  FormatDouble("%.3g", s.peak_frequency_Hz / 1e3) + " kHz, " +
                  FormatDouble("%.2g", s.peak_ratio) +
                  " times the level of white noise: likely dynamics faster than the model's.");
  }
  const ResidualTimeInPhase& t = d.time_in_phase;
  const auto bins = [&](const std::vector<double>& v) {
    std::string text;
    for (std::size_t b = 0; b < v.size(); ++b) text += (b ? ", " : "") + FormatDouble("%.3g", v[b]);
    return text;
  };
  const bool short_circuit = result.phase == Phase::kShortCircuit;
  if (t.growing) {
    const bool grows = t.square_slope_A2 > 0;
    out.push_back("The misfit " + std::string(grows ? "grows towards the end" : "shrinks towards the end") +
                  " of the " + phase + " (residual rms per fifth of the phase: " + bins(t.bin_rms_A) +
                  " A; t = " + FormatDouble("%.3g", t.square_trend_t) + "): " +
                  (short_circuit ? "likely a change of the bridge the model lacks (a neck narrowing before rupture?)."
                                 : "likely a change of the arc the model lacks (the arc length changing?)."));
  }
  if (t.drift) {
    out.push_back("The mean residual drifts along the " + phase + " (per fifth of the phase: " +
                  bins(t.bin_mean_A) + " A; t = " + FormatDouble("%.3g", t.mean_trend_t) + "): " +
                  (short_circuit ? "likely the bridge changing during the short circuit (a neck?)."
                                 : "likely a drift along the arc the model lacks (the arc length changing?)."));
  }
  const ResidualDelay& delay = d.delay;
  if (delay.significant) {
    out.push_back("In the " + phase + " the current follows E_W " + std::to_string(delay.best_samples) +
                  " sample" + (delay.best_samples == 1 ? "" : "s") +
                  " late (the sum of squares falls from " +
                  FormatDouble("%.4g", delay.sum_squares_A2.front()) + " to " +
                  FormatDouble("%.4g", delay.sum_squares_A2[static_cast<std::size_t>(delay.best_samples)]) +
                  " A^2 with E_W delayed): likely the inverter or the sensors lag.");
  }
  return out;
}

}  // namespace gmaw::ident_internal
