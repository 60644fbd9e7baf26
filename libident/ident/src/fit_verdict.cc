// Whether a converged fit may be used, the logs' agreement with the joint
// model, and the diagnosis of an unusable fit (model_identification.h).

#include "fit_verdict.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gmaw/core/chi_square.h"
#include "gmaw/core/number_text.h"

namespace gmaw::ident_internal {
namespace {

std::string G(double value) { return FormatDouble("%.3g", value); }

// The current's noise sd in one phase's segments, from its second
// differences (6 sigma^2 for white noise; median of chi^2_1 = 0.4549).
double NoiseFloor_A(const std::vector<WeldLog>& logs,
                    const std::vector<std::vector<PhaseSegment>>& segments, Phase phase) {
  // Every stride-th sample, some 2 10^4 in all: the median of that many
  // squares is within 2 % of the whole's (its standard error is about
  // 1.25 / sqrt(n) of the median), at a small part of the cost.
  constexpr std::size_t kSamples = 20000;
  std::size_t available = 0;
  for (std::size_t l = 0; l < logs.size(); ++l) {
    for (const PhaseSegment& s : segments[l]) {
      if (s.phase == phase && s.end > s.begin + 2) available += s.end - s.begin - 2;
    }
  }
  const std::size_t stride = std::max<std::size_t>(1, available / kSamples);
  std::vector<double> squares;
  squares.reserve(available / stride + segments.size() + 1);
  for (std::size_t l = 0; l < logs.size(); ++l) {
    const SampleColumn& i = logs[l].i_w_A;
    for (const PhaseSegment& s : segments[l]) {
      if (s.phase != phase) continue;
      for (std::size_t n = s.begin + 1; n + 1 < s.end && n + 1 < i.size(); n += stride) {
        const double d2 = i[n + 1] - 2 * i[n] + i[n - 1];
        squares.push_back(d2 * d2);
      }
    }
  }
  if (squares.empty()) return 0;
  const auto mid = squares.begin() + static_cast<std::ptrdiff_t>(squares.size() / 2);
  std::nth_element(squares.begin(), mid, squares.end());
  constexpr double kMedianChiSquare1 = 0.4549;
  return std::sqrt(*mid / kMedianChiSquare1 / 6.0);
}

double Median(std::vector<double> x) {
  if (x.empty()) return 0;
  const auto mid = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
  std::nth_element(x.begin(), mid, x.end());
  return *mid;
}

double Mean(const std::vector<double>& x) {
  double sum = 0;
  for (const double v : x) sum += v;
  return x.empty() ? 0.0 : sum / static_cast<double>(x.size());
}

// L and R_L from the source's equation over every sample, by least
// squares over windows of about 0.5 ms:
//   sum (E_W - u) dt = L (i[n+w] - i[n]) + R_L sum i dt.
struct SourceFromLogs {
  double L_H = std::nan("");
  double RL_ohm = std::nan("");
};

SourceFromLogs SourceFromTheLogs(const std::vector<WeldLog>& logs) {
  double sxx = 0, sxz = 0, szz = 0, sxy = 0, szy = 0;
  for (const WeldLog& log : logs) {
    const std::size_t n = log.size();
    if (n < 3) continue;
    // The window from the log's own mean step (a log made in memory may
    // not carry its rate).
    const double step_s = (log.time_s.back() - log.time_s.front()) / static_cast<double>(n - 1);
    const std::size_t w = std::max<std::size_t>(
        2, static_cast<std::size_t>(std::lround(0.5e-3 / step_s)));
    for (std::size_t a = 0; a + w < n; a += w) {
      double y = 0, z = 0;
      for (std::size_t m = a; m < a + w; ++m) {
        const double dt = log.time_s[m + 1] - log.time_s[m];
        y += (log.e_w_V[m] - log.u_arc_V[m]) * dt;
        z += log.i_w_A[m] * dt;
      }
      const double x = log.i_w_A[a + w] - log.i_w_A[a];
      sxx += x * x;
      sxz += x * z;
      szz += z * z;
      sxy += x * y;
      szy += z * y;
    }
  }
  SourceFromLogs source;
  const double det = sxx * szz - sxz * sxz;
  if (!(det > 1e-12 * sxx * szz)) return source;
  source.L_H = (szz * sxy - sxz * szy) / det;
  source.RL_ohm = (sxx * szy - sxz * sxy) / det;
  return source;
}

// The fraction of joint-voltage samples within a window of 5 % of their
// range around `level`, and the least such fraction between the two bands
// (the valley a threshold belongs in) with the level there.
struct ThresholdCheck {
  double at_threshold = 0;
  double valley = 0;
  double valley_V = 0;
};

ThresholdCheck CheckThreshold(const std::vector<WeldLog>& logs, double threshold_V) {
  std::vector<double> u;
  for (const WeldLog& log : logs) u.insert(u.end(), log.u_arc_V.begin(), log.u_arc_V.end());
  std::sort(u.begin(), u.end());
  ThresholdCheck check;
  if (u.size() < 100) return check;
  const double lo = u[u.size() / 100], hi = u[u.size() - 1 - u.size() / 100];
  if (!(hi > lo)) return check;
  constexpr int kBins = 20;
  const double width = (hi - lo) / kBins;
  const auto fraction = [&](double centre) {
    const auto a = std::lower_bound(u.begin(), u.end(), centre - width / 2);
    const auto b = std::upper_bound(u.begin(), u.end(), centre + width / 2);
    return static_cast<double>(b - a) / static_cast<double>(u.size());
  };
  check.at_threshold = fraction(threshold_V);
  // The valley: the emptiest bin between the fullest bin of the lower and
  // of the upper half of the range.
  std::vector<double> bins(kBins);
  for (int k = 0; k < kBins; ++k) bins[static_cast<std::size_t>(k)] = fraction(lo + (k + 0.5) * width);
  const auto low_peak = std::max_element(bins.begin(), bins.begin() + kBins / 2);
  const auto high_peak = std::max_element(bins.begin() + kBins / 2, bins.end());
  const auto valley = std::min_element(low_peak, high_peak + 1);
  check.valley = *valley;
  check.valley_V = lo + (static_cast<double>(valley - bins.begin()) + 0.5) * width;
  return check;
}

void JudgePhase(const PhaseIdentification& phase, double noise_sd_A,
                const IdentificationOptions& options, FitVerdict* verdict) {
  const std::string name = PhaseName(phase.phase);
  for (const ParameterEstimate& e : phase.parameters) {
    if (e.at_bound && std::isfinite(e.relative_std_error) &&
        e.relative_std_error < options.max_relative_std_error) {
      verdict->reasons.push_back(name + ": " + e.name + " ran to the bound of its physical range (" +
                                 G(e.value) + ") and the data hold it there (+/-" +
                                 G(100 * e.relative_std_error) +
                                 " %): no model in the range fits these logs");
    }
  }
  const FitStatistics& fit = phase.fit;
  const double rms = std::sqrt(fit.mse_current_A2);
  const bool beyond_noise = rms > kNoiseFloorFactor * noise_sd_A;
  if (fit.nrmse_current_pct > kUnusableNrmse_pct && beyond_noise) {
    verdict->reasons.push_back(name + ": the current's NRMSE is " + G(fit.nrmse_current_pct) +
                               " % (unusable above " + G(kUnusableNrmse_pct) +
                               " %), its residual RMS " + G(rms) + " A against a noise floor of " +
                               G(noise_sd_A) + " A");
  }
  const std::vector<double>& r = phase.residuals.autocorrelation;
  if (!r.empty() && beyond_noise &&
      *std::min_element(r.begin(), r.end()) >= kSlowResidual) {
    verdict->reasons.push_back(name + ": the residuals are a slow error, not noise (r(k) >= " +
                               G(kSlowResidual) + " at every lag up to " +
                               std::to_string(r.size()) + ")");
  }
}

}  // namespace

std::vector<LogAgreement> CompareLogs(const std::vector<WeldLog>& logs,
                                      const ModelIdentification& joint,
                                      const IdentificationOptions& options,
                                      const IdentifyFunction& identify) {
  std::vector<LogAgreement> agreement;
  for (const WeldLog& log : logs) {
    LogAgreement entry;
    entry.path = log.path;
    const ModelIdentification own = identify(log);
    entry.fitted_alone = own.IsUsable();
    if (entry.fitted_alone) {
      const ModelValidation scored = ValidateModel(joint.model, log, options);
      for (const Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
        const bool sc = phase == Phase::kShortCircuit;
        PhaseAgreement& a = sc ? entry.short_circuit : entry.arc;
        const FitStatistics& mine = own.phase(phase).fit;
        const FitStatistics& theirs = sc ? scored.short_circuit : scored.arc;
        a.samples = mine.samples;
        a.mse_own_A2 = mine.mse_current_A2;
        a.mse_joint_A2 = theirs.mse_current_A2;
        a.dof = static_cast<int>(own.phase(phase).parameters.size());
        a.lr_statistic = a.mse_own_A2 > 0 && a.mse_joint_A2 > a.mse_own_A2
                             ? static_cast<double>(a.samples) *
                                   std::log(a.mse_joint_A2 / a.mse_own_A2)
                             : 0.0;
        a.p_value = ChiSquareSurvival(a.lr_statistic, a.dof);
        a.agrees = !(a.p_value < kAgreementPValue &&
                     a.mse_joint_A2 > kAgreementMseRatio * a.mse_own_A2);
      }
    }
    agreement.push_back(entry);
  }
  return agreement;
}

FitVerdict JudgeFit(const std::vector<WeldLog>& logs, const ModelIdentification& id,
                    const IdentificationOptions& options) {
  FitVerdict verdict;
  verdict.noise_sd_current_sc_A = NoiseFloor_A(logs, id.segments, Phase::kShortCircuit);
  verdict.noise_sd_current_arc_A = NoiseFloor_A(logs, id.segments, Phase::kArc);
  JudgePhase(id.short_circuit, verdict.noise_sd_current_sc_A, options, &verdict);
  JudgePhase(id.arc, verdict.noise_sd_current_arc_A, options, &verdict);
  std::string disagree;
  for (const LogAgreement& a : id.agreement) {
    if (a.agrees()) continue;
    disagree += (disagree.empty() ? "" : ", ") + a.path + " (";
    bool first = true;
    for (const PhaseAgreement* p : {&a.short_circuit, &a.arc}) {
      if (p->agrees) continue;
      disagree += std::string(first ? "" : "; ") +
                  (p == &a.short_circuit ? "short circuit" : "arc") + " MSE " +
                  G(p->mse_joint_A2) + " A^2 with the joint model against " + G(p->mse_own_A2) +
                  " A^2 alone, p = " + FormatDouble("%.2g", p->p_value);
      first = false;
    }
    disagree += ")";
  }
  if (!disagree.empty()) {
    verdict.reasons.push_back("the logs do not share one model: " + disagree);
    verdict.causes.push_back(
        "logs at different set-points (wire feed, E_W, stick-out) have different arcs: "
        "identify one model per set-point, one gmaw-ident per log");
  }
  verdict.usable = verdict.reasons.empty();
  const SourceFromLogs source = SourceFromTheLogs(logs);
  verdict.L_from_logs_H = source.L_H;
  verdict.RL_from_logs_ohm = source.RL_ohm;
  if (verdict.usable) return verdict;

  // The diagnosis.
  std::vector<double> i, e, u;
  double sc_duration_s = 0;
  std::size_t sc_count = 0;
  for (std::size_t l = 0; l < logs.size(); ++l) {
    i.insert(i.end(), logs[l].i_w_A.begin(), logs[l].i_w_A.end());
    e.insert(e.end(), logs[l].e_w_V.begin(), logs[l].e_w_V.end());
    u.insert(u.end(), logs[l].u_arc_V.begin(), logs[l].u_arc_V.end());
    for (const PhaseSegment& s : id.segments[l]) {
      if (s.phase != Phase::kShortCircuit) continue;
      sc_duration_s += s.duration_s();
      ++sc_count;
    }
  }
  const double mean_sc_s = sc_count ? sc_duration_s / static_cast<double>(sc_count) : 0.0;
  const double L_data = verdict.L_from_logs_H;  // NaN when the logs do not show it
  const double L_known = id.model.known.L_H;
  std::vector<std::string>& causes = verdict.causes;
  if (Median(i) < 0) {
    causes.push_back("the current channel looks inverted: its median is " + G(Median(i)) +
                     " A, and a weld current is positive");
  } else if (Median(u) < 0) {
    causes.push_back("the joint-voltage channel looks inverted: its median is " + G(Median(u)) +
                     " V");
  } else if (Median(e) < 0) {
    causes.push_back("the source-voltage channel E_W looks inverted: its median is " +
                     G(Median(e)) + " V");
  } else if (Mean(e) < Mean(u)) {
    causes.push_back("E_W and u_arc look swapped: the mean source voltage " + G(Mean(e)) +
                     " V is below the mean joint voltage " + G(Mean(u)) +
                     " V, and E_W = L di/dt + R_L i + u_arc averages above it");
  } else if (!(L_data > 0)) {
    causes.push_back("the logs give a negative L (" + G(L_data) +
                     " H from E_W = L di/dt + R_L i + u_arc): a channel's sign or the "
                     "channels' order is wrong");
  } else if (L_known > 10 * L_data) {
    const double ratio = L_known / L_data;
    causes.push_back("the known L_H = " + G(L_known) + " H is " + G(ratio) +
                     " times the " + G(L_data) +
                     " H the logs show (E_W = L di/dt + R_L i + u_arc)" +
                     (ratio > 300 && ratio < 3000
                          ? ": L in mH typed as H? (L_H=" + G(L_known * 1e-3) + ")"
                          : ": is the known L_H right?"));
  } else if (L_known < 0.1 * L_data) {
    if (mean_sc_s > 0.1) {
      causes.push_back("the time looks read in s where the log has ms: its short circuits "
                       "last " + G(mean_sc_s) + " s on average (they last milliseconds), and "
                       "the logs show L = " + G(L_data) + " H against the known " +
                       G(L_known) + " H (--units time=ms)");
    } else {
      causes.push_back("the known L_H = " + G(L_known) + " H is " + G(L_data / L_known) +
                       " times below the " + G(L_data) + " H the logs show: is it in the "
                       "wrong unit?");
    }
  }
  // R_L: its own estimate is good to a few milliohms; a known value off
  // by half of itself and 5 mOhm is a wrong cable or a unit.
  const double RL_known = id.model.known.RL_ohm;
  const double RL_data = verdict.RL_from_logs_ohm;
  constexpr double kRlSlack_ohm = 5e-3;
  if (std::isfinite(RL_data) && RL_data > 0 &&
      std::abs(RL_known - RL_data) > std::max(kRlSlack_ohm, 0.5 * std::max(RL_known, RL_data))) {
    causes.push_back("the known RL_ohm = " + G(RL_known) + " ohm differs from the " + G(RL_data) +
                     " ohm the logs show (E_W - u_arc = L di/dt + R_L i): is it the source's "
                     "and its cable's resistance, in ohm?");
  }
  const ThresholdCheck threshold = CheckThreshold(logs, options.segmentation.threshold_V);
  constexpr double kBandFactor = 4.0;  // a band holds several times the valley's samples
  constexpr double kBandMinimum = 0.02;
  if (threshold.at_threshold > kBandMinimum &&
      threshold.at_threshold > kBandFactor * threshold.valley) {
    causes.push_back("the phase threshold " + G(options.segmentation.threshold_V) +
                     " V lies inside a band of the joint voltage (" +
                     G(100 * threshold.at_threshold) + " % of the samples near it, " +
                     G(100 * threshold.valley) + " % in the valley between the short "
                     "circuits and the arcs, near " + G(threshold.valley_V) +
                     " V): set --threshold-V in that valley");
  }
  if (causes.empty()) {
    causes.push_back("none of the usual causes shows (L_H's unit, a channel's sign, swapped "
                     "channels, the time's unit, the phase threshold): the process may not "
                     "be the switched circuit this model is");
  }
  return verdict;
}

}  // namespace gmaw::ident_internal

namespace gmaw {

std::string FitVerdict::Text() const {
  std::string text;
  for (const std::string& reason : reasons) text += (text.empty() ? "" : "; ") + reason;
  if (!causes.empty()) {
    text += ". Likely cause: ";
    for (std::size_t k = 0; k < causes.size(); ++k) text += (k ? "; " : "") + causes[k];
  }
  return text;
}

}  // namespace gmaw
