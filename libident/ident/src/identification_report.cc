#include "gmaw/ident/identification_report.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "gmaw/ident/identification_segment.h"
#include "gmaw/core/number_text.h"

namespace gmaw {
namespace {

// Metal-transfer cycles per span of the whole-log envelope: enough that
// every span holds a whole cycle's peak and trough, so the envelope
// follows the process, not the spans' phase; between 20 and 300 spans.
constexpr double kCyclesPerEnvelopeSpan = 3.0;
// The zoom shows this many metal-transfer cycles, as the paper's figure.
constexpr double kZoomCycles = 4.0;

std::string Num(double value, const char* format = "%.4g") {
  return std::isfinite(value) ? FormatDouble(format, value) : "n/a";
}

// The model's current and joint voltage over one log, each segment
// simulated from its fitted initial current; NaN where no segment was fitted.
struct SimulatedLog {
  std::vector<double> current_A, voltage_V;
};

SimulatedLog Simulate(const IdentificationResult& result, const std::vector<WeldLog>& logs,
                      std::size_t log_index, const IdentificationOptions& options) {
  const ModelIdentification& id = result.identification;
  const WeldLog& log = logs[log_index];
  SimulatedLog simulated;
  simulated.current_A.assign(log.size(), std::numeric_limits<double>::quiet_NaN());
  simulated.voltage_V = simulated.current_A;
  SegmentPrediction prediction;
  for (const Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    const IdentificationData data = PrepareIdentificationData(logs, id.segments, phase, options);
    const auto steps = DiscretiseSteps(id.model, phase, data.steps_s);
    const std::vector<double>& initial = id.phase(phase).initial_currents_A;
    for (std::size_t k = 0; k < data.segments.size() && k < initial.size(); ++k) {
      const IdentificationSegment& segment = data.segments[k];
      if (segment.log_index != log_index) continue;
      PredictSegment(id.model, phase, steps, segment, initial[k], false, &prediction);
      std::copy(prediction.current_A.begin(), prediction.current_A.end(),
                simulated.current_A.begin() + static_cast<std::ptrdiff_t>(segment.begin));
      std::copy(prediction.voltage_V.begin(), prediction.voltage_V.end(),
                simulated.voltage_V.begin() + static_cast<std::ptrdiff_t>(segment.begin));
    }
  }
  return simulated;
}

// (t, y) over [begin, end) with the NaN samples left out, times scaled.
// (Times and values from a log's columns or from a simulation's vectors.)
template <typename Times, typename Values>
FigureSeries Series(const std::string& title, const Times& t,
                    const Values& y, std::size_t begin, std::size_t end,
                    double time_scale, const std::string& style, std::size_t max_points) {
  std::vector<double> x_kept, y_kept;
  for (std::size_t k = begin; k < end; ++k) {
    if (std::isnan(y[k])) continue;
    x_kept.push_back(t[k] * time_scale);
    y_kept.push_back(y[k]);
  }
  FigureSeries series;
  series.title = title;
  series.style = style;
  if (max_points > 0 && x_kept.size() > max_points) {
    DecimateMinMax(x_kept, y_kept, max_points, &series.x, &series.y);
  } else {
    series.x = std::move(x_kept);
    series.y = std::move(y_kept);
  }
  return series;
}

// The upper and lower envelopes of y over [begin, end): its maximum and
// minimum in each of `buckets` equal spans of samples, at the span's
// middle time. Over a whole log of thousands of cycles a trace is a solid
// band; its envelope shows where the peaks and troughs go.
template <typename Times, typename Values>
std::pair<FigureSeries, FigureSeries> Envelope(const std::string& title,
                                               const Times& t,
                                               const Values& y, std::size_t begin,
                                               std::size_t end, std::size_t buckets,
                                               const std::string& style) {
  FigureSeries upper{title, {}, {}, style}, lower{"", {}, {}, style};
  const std::size_t n = end - begin;
  const std::size_t spans = std::clamp<std::size_t>(buckets, 1, std::max<std::size_t>(1, n));
  for (std::size_t j = 0; j < spans; ++j) {
    const std::size_t first = begin + j * n / spans;
    const std::size_t last = begin + (j + 1) * n / spans;
    if (last <= first) continue;
    double hi = -std::numeric_limits<double>::infinity(), lo = -hi;
    for (std::size_t k = first; k < last; ++k) {
      if (std::isnan(y[k])) continue;
      hi = std::max(hi, static_cast<double>(y[k]));
      lo = std::min(lo, static_cast<double>(y[k]));
    }
    if (!std::isfinite(hi)) continue;
    const double mid_s = 0.5 * (t[first] + t[last - 1]);
    upper.x.push_back(mid_s);
    upper.y.push_back(hi);
    lower.x.push_back(mid_s);
    lower.y.push_back(lo);
  }
  return {upper, lower};
}

// The whole log: the measured and the simulated envelopes (grey, and the
// model's in colour), the current's fit per phase (100 - NRMSE, %) and the
// joint voltage's MSE in the titles.
Figure WholeLogEnvelope(const WeldLog& log, const SimulatedLog& simulated,
                        const ModelIdentification& id, std::size_t buckets) {
  const auto fit = [](const PhaseIdentification& phase) {
    return Num(phase.fit.fit_current_pct, "%.3g") + " %";
  };
  const auto mse = [](const PhaseIdentification& phase) {
    return Num(phase.fit.mse_voltage_V2, "%.3g") + " V^2";
  };
  Figure figure;
  FigurePanel current{"weld current: envelope of each 1/" + std::to_string(buckets) +
                          " of the log; fit " + fit(id.short_circuit) + " (short circuit), " +
                          fit(id.arc) + " (arc)",
                      "time (s)", "i_{w} (A)", {}, {}, {}, false, false, false, {}};
  FigurePanel voltage{"joint voltage: MSE " + mse(id.short_circuit) + " (short circuit), " +
                          mse(id.arc) + " (arc)",
                      "time (s)", "u_{arc} (V)", {}, {}, {}, false, false, false, {}};
  const auto add = [&](FigurePanel& panel, const SampleColumn& measured,
                       const std::vector<double>& model, const std::string& colour) {
    auto [m_hi, m_lo] = Envelope("measured, max and min", log.time_s, measured, 0, log.size(),
                                 buckets, "lines lw 2.5 lc rgb '#9e9e9e'");
    auto [s_hi, s_lo] = Envelope("model, max and min", log.time_s, model, 0, log.size(), buckets,
                                 "lines lw 1.2 lc rgb '" + colour + "'");
    panel.series = {m_hi, m_lo, s_hi, s_lo};
    panel.commands.push_back("set key outside bottom center horizontal");
  };
  add(current, log.i_w_A, simulated.current_A, "#c62828");
  add(voltage, log.u_arc_V, simulated.voltage_V, "#1565c0");
  figure.panels = {current, voltage};
  return figure;
}

// The window of about kZoomCycles cycles from the short circuit whose
// current residual (model - measured) has the largest rms over its cycle:
// where the model is worst.
std::pair<std::size_t, std::size_t> WorstCycleWindow(const WeldLog& log,
                                                     const SimulatedLog& simulated,
                                                     const std::vector<PhaseSegment>& segments,
                                                     const ModelIdentification& id) {
  const double cycle_s = id.short_circuit.fit.mean_segment_duration_s +
                         id.arc.fit.mean_segment_duration_s;
  std::size_t begin = 0;
  double worst = -1;
  for (const PhaseSegment& segment : segments) {
    if (segment.phase != Phase::kShortCircuit) continue;
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t k = segment.begin;
         k < log.size() && log.time_s[k] < segment.start_s + cycle_s; ++k) {
      const double e = simulated.current_A[k] - log.i_w_A[k];
      if (std::isnan(e)) continue;
      sum += e * e;
      ++count;
    }
    if (count > 0 && sum / count > worst) {
      worst = sum / count;
      begin = segment.begin;
    }
  }
  const double end_s = log.time_s[begin] + kZoomCycles * cycle_s;
  std::size_t end = begin;
  while (end < log.size() && log.time_s[end] < end_s) ++end;
  return {begin, end};
}

Figure Comparison(const WeldLog& log, const SimulatedLog& simulated, std::size_t begin,
                  std::size_t end, double time_scale, const std::string& time_label,
                  std::size_t max_points) {
  Figure figure;
  // Over a few cycles each sample shows as a dot under the model's line;
  // over the whole log they are too many and are drawn as a trace.
  const std::string measured = max_points > 0 ? "lines lw 1 lc rgb '#9e9e9e'"
                                              : "points pt 7 ps 0.35 lc rgb '#757575'";
  FigurePanel current{"weld current", time_label, "i_{w} (A)", {}, {}, {}, false, false, false, {}};
  current.series.push_back(Series("measured", log.time_s, log.i_w_A, begin, end, time_scale,
                                  measured, max_points));
  current.series.push_back(Series("model", log.time_s, simulated.current_A, begin, end,
                                  time_scale, "lines lw 1.5 lc rgb '#c62828'", max_points));
  FigurePanel voltage{"joint voltage", time_label, "u_{arc} (V)", {}, {}, {}, false, false, false, {}};
  voltage.series.push_back(Series("measured", log.time_s, log.u_arc_V, begin, end, time_scale,
                                  measured, max_points));
  voltage.series.push_back(Series("model", log.time_s, simulated.voltage_V, begin, end,
                                  time_scale, "lines lw 1.5 lc rgb '#1565c0'", max_points));
  figure.panels = {current, voltage};
  return figure;
}

// A window of about kZoomCycles cycles starting at the short circuit
// nearest the middle of the log.
std::pair<std::size_t, std::size_t> ZoomWindow(const WeldLog& log,
                                               const std::vector<PhaseSegment>& segments,
                                               const ModelIdentification& id) {
  const double cycle_s = id.short_circuit.fit.mean_segment_duration_s +
                         id.arc.fit.mean_segment_duration_s;
  const double middle_s = 0.5 * (log.time_s.front() + log.time_s.back());
  std::size_t begin = 0;
  double best = std::numeric_limits<double>::infinity();
  for (const PhaseSegment& segment : segments) {
    if (segment.phase != Phase::kShortCircuit) continue;
    const double distance = std::abs(segment.start_s - middle_s);
    if (distance < best) {
      best = distance;
      begin = segment.begin;
    }
  }
  const double end_s = log.time_s[begin] + kZoomCycles * cycle_s;
  std::size_t end = begin;
  while (end < log.size() && log.time_s[end] < end_s) ++end;
  return {begin, end};
}

void PhaseSection(HtmlReport& report, const PhaseIdentification& phase) {
  report.AddHeading(phase.phase == Phase::kArc ? "Arc" : "Short circuit");
  std::vector<std::vector<std::string>> rows;
  for (const ParameterEstimate& e : phase.parameters) {
    rows.push_back({e.name, Num(e.value, "%.6g"), Num(e.std_error, "%.3g"),
                    Num(100.0 * e.relative_std_error, "%.3g"), Num(e.ci95_low, "%.6g"),
                    Num(e.ci95_high, "%.6g")});
  }
  report.AddTable({"parameter", "estimate", "std error", "relative (%)", "95 % low", "95 % high"},
                  rows, "Estimates with their standard errors and 95 % intervals");
  std::vector<std::string> header = {""};
  std::vector<std::vector<std::string>> correlation;
  for (std::size_t a = 0; a < phase.parameters.size(); ++a) {
    header.push_back(phase.parameters[a].name);
    std::vector<std::string> row = {phase.parameters[a].name};
    for (std::size_t b = 0; b < phase.parameters.size(); ++b) {
      row.push_back(Num(phase.correlation(static_cast<Eigen::Index>(a),
                                          static_cast<Eigen::Index>(b)), "%.3f"));
    }
    correlation.push_back(row);
  }
  report.AddTable(header, correlation, "Correlation of the estimates");
  const FitStatistics& fit = phase.fit;
  const IdentificationExclusions& ex = phase.exclusions;
  report.AddTable(
      {"quantity", "value"},
      {{"segments", std::to_string(fit.segments)},
       {"current samples in the criterion", std::to_string(fit.samples)},
       {"MSE current (A^2)", Num(fit.mse_current_A2)},
       {"MSE joint voltage (V^2)", Num(fit.mse_voltage_V2)},
       {"NRMSE current (%)", Num(fit.nrmse_current_pct, "%.3g")},
       {"noise variance, current (A^2)", Num(fit.noise_variance_current_A2)},
       {"residual lags outside the 99 % band",
        std::to_string(phase.residuals.autocorrelation_outside) + " of " +
            std::to_string(phase.residuals.autocorrelation.size())},
       {"left out: after / before switches",
        std::to_string(ex.samples_after_switch) + " / " + std::to_string(ex.samples_before_switch)},
       {"left out: ADC full scale (current / voltage)",
        std::to_string(ex.samples_current_full_scale) + " / " +
            std::to_string(ex.samples_voltage_full_scale)},
       {"segments dropped (gap / too short)",
        std::to_string(ex.segments_with_gap) + " / " + std::to_string(ex.segments_too_short)},
       {"solver", std::string(TerminationName(phase.summary.termination)) + ", " +
                      std::to_string(phase.summary.iterations) + " iterations: " +
                      phase.summary.message}},
      "Fit");
  for (const std::string& warning : phase.warnings) report.AddWarning(warning);
}

FigurePanel Autocorrelation(const PhaseIdentification& phase) {
  FigurePanel panel{std::string("residual autocorrelation, ") + PhaseName(phase.phase),
                    "lag (samples)", "r(k)", {}, {}, {}, false, false, false, {}};
  FigureSeries r{"r(k)", {}, phase.residuals.autocorrelation, "impulses lw 2 lc rgb '#6a1b9a'"};
  for (std::size_t k = 0; k < r.y.size(); ++k) r.x.push_back(static_cast<double>(k + 1));
  const double band = phase.residuals.band99;
  const double last = static_cast<double>(r.y.size());
  panel.series.push_back(r);
  panel.series.push_back({"99 % band", {0.5, last + 0.5}, {band, band}, "lines dt 2 lc rgb '#555555'"});
  panel.series.push_back({"", {0.5, last + 0.5}, {-band, -band}, "lines dt 2 lc rgb '#555555'"});
  return panel;
}

void ModelAgainstLog(HtmlReport& report, const IdentificationResult& result,
                     const std::vector<WeldLog>& logs, const IdentificationOptions& options,
                     const std::string& where) {
  const ModelIdentification& id = result.identification;
  if (!logs.empty() && logs.front().size() > 1) {
    const WeldLog& log = logs.front();
    const SimulatedLog simulated = Simulate(result, logs, 0, options);
    report.AddHeading("Model against the log" + where);
    const double cycle_s =
        id.short_circuit.fit.mean_segment_duration_s + id.arc.fit.mean_segment_duration_s;
    const double duration_s = log.time_s.back() - log.time_s.front();
    const std::size_t spans = static_cast<std::size_t>(std::clamp(
        cycle_s > 0 ? duration_s / (kCyclesPerEnvelopeSpan * cycle_s) : 300.0, 20.0, 300.0));
    report.AddFigure(WholeLogEnvelope(log, simulated, id, spans),
                     "The whole of " + log.path + ": the envelopes of the measured (grey) and "
                     "simulated (from E_W) traces, the fit per phase in the titles");
    const auto [begin, end] = ZoomWindow(log, id.segments.front(), id);
    if (end > begin + 1) {
      report.AddFigure(Comparison(log, simulated, begin, end, 1e3, "time (ms)", 0),
                       "A few cycles: the paper's \"Switched model vs experimental data\"");
      Figure residuals;
      FigurePanel panel{"current residual, model - measured", "time (ms)", "(A)",
                        {}, {}, {}, false, false, false, {}};
      std::vector<double> e(log.size(), std::numeric_limits<double>::quiet_NaN());
      for (std::size_t k = begin; k < end; ++k) e[k] = simulated.current_A[k] - log.i_w_A[k];
      panel.series.push_back(Series("", log.time_s, e, begin, end, 1e3,
                                    "points pt 7 ps 0.3 lc rgb '#37474f'", 0));
      residuals.panels = {panel, Autocorrelation(id.short_circuit), Autocorrelation(id.arc)};
      report.AddFigure(residuals,
                       "Residuals over the same cycles (the samples next to each switch "
                       "are not in the criterion), and their autocorrelation per phase");
    }
    const auto [worst_begin, worst_end] =
        WorstCycleWindow(log, simulated, id.segments.front(), id);
    if (worst_end > worst_begin + 1 && worst_begin != begin) {
      report.AddFigure(Comparison(log, simulated, worst_begin, worst_end, 1e3, "time (ms)", 0),
                       "The cycles where the model fits worst (the largest rms current "
                       "residual over a cycle from a short circuit's onset)");
    }
  }
}

// The parameter's label with its unit, for a figure's axis.
std::string ParameterAxis(int index) {
  static const char* const kAxis[kFamilyParameterCount] = {
      "R_{1} (ohm)", "R_{2} (ohm)", "C (F)", "R_{arc} (ohm)", "E_{ac} (V)"};
  return kAxis[index];
}

// Points on the family's curve across its range, for the figures.
constexpr int kFamilyCurvePoints = 61;

// One parameter against the set-point: each point's estimate with its
// 95 % interval, the family's curve and its 95 % band.
Figure FamilyFigure(const ModelFamily& family, int index) {
  const std::string unit = SetPointUnit(family.variable);
  const std::string x_label = (family.variable == SetPointVariable::kWireFeedSpeed
                                   ? "wire feed speed ("
                                   : "voltage set-point (") + unit + ")";
  const ParameterFamily& curve = family.parameters[index];
  FigurePanel panel{ParameterAxis(index) + " across the procedure: family of degree " +
                        std::to_string(curve.degree),
                    x_label, ParameterAxis(index), {}, {}, {}, false, false, false, {}};
  FigureSeries band{"family, 95 % band", {}, {},
                    "filledcurves closed fc rgb '#90caf9' fs transparent solid 0.45 noborder"};
  FigureSeries line{"family", {}, {}, "lines lw 2 lc rgb '#1565c0'"};
  std::vector<double> lower;
  for (int k = 0; k < kFamilyCurvePoints; ++k) {
    const double s = family.min_set_point() +
                     (family.max_set_point() - family.min_set_point()) * k / (kFamilyCurvePoints - 1);
    const PointEstimate e = family.Estimate(index, s);
    line.x.push_back(s);
    line.y.push_back(e.value);
    band.x.push_back(s);
    band.y.push_back(e.ci95_high);
    lower.push_back(e.ci95_low);
  }
  for (int k = kFamilyCurvePoints - 1; k >= 0; --k) {
    band.x.push_back(line.x[static_cast<std::size_t>(k)]);
    band.y.push_back(lower[static_cast<std::size_t>(k)]);
  }
  panel.series = {band, line};
  FigureSeries points{"operating points, 95 % interval", {}, {}, "points pt 7 ps 0.9 lc rgb '#c62828'"};
  for (const OperatingPoint& point : family.points) {
    const PointEstimate& e = point.estimates[index];
    points.x.push_back(point.set_point);
    points.y.push_back(e.value);
    panel.series.push_back({"", {point.set_point, point.set_point}, {e.ci95_low, e.ci95_high},
                            "lines lw 1.5 lc rgb '#c62828'"});
  }
  panel.series.push_back(points);
  const double margin = 0.05 * (family.max_set_point() - family.min_set_point());
  panel.x_range = std::make_pair(family.min_set_point() - margin, family.max_set_point() + margin);
  panel.commands.push_back("set key outside bottom center horizontal");
  Figure figure;
  figure.panels = {panel};
  figure.panel_height_px = 300;
  return figure;
}

std::vector<std::string> SharedRow(const char* phase, const SharedParametersTest& t) {
  return {phase, std::to_string(t.samples), Num(t.sse_shared_A2, "%.6g"),
          Num(t.sse_separate_A2, "%.6g"), Num(t.lr_statistic, "%.4g"), std::to_string(t.dof),
          Num(t.p_value, "%.3g"), Num(t.aic_shared, "%.8g"), Num(t.aic_separate, "%.8g"),
          t.shared ? "shared" : "not shared"};
}

void FamilySection(HtmlReport& report, const OperatingPointsIdentification& op) {
  const ModelFamily& family = op.family;
  report.AddHeading("Across the welding procedure");
  report.AddParagraph(
      "The logs are at " + std::to_string(op.points.size()) + " set-points from " +
      FormatSetPoint({op.variable, family.min_set_point()}) + " to " +
      FormatSetPoint({op.variable, family.max_set_point()}) +
      ". Each operating point is identified on its own logs alone (the logs' agreement is "
      "tested inside a point only); each parameter is then a polynomial of low degree in the "
      "set-point, weighted by the points' standard errors (operating_points.h). The model's "
      "top-level parameters are the family at its centre, " +
      FormatSetPoint({op.variable, family.centre()}) + "; the per-phase statistics below are "
      "the fit at the operating point nearest it.");
  std::vector<std::string> header = {"set-point", "logs"};
  for (int index = 0; index < kFamilyParameterCount; ++index) header.push_back(FamilyParameterName(index));
  header.push_back("verdict");
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k = 0; k < op.points.size(); ++k) {
    const OperatingPointIdentification& point = op.points[k];
    std::string logs;
    for (const std::string& path : point.log_paths) logs += (logs.empty() ? "" : ", ") + path;
    std::vector<std::string> row = {FormatSetPoint({op.variable, point.set_point}), logs};
    for (int index = 0; index < kFamilyParameterCount; ++index) {
      const PointEstimate& e = family.points[k].estimates[index];
      row.push_back(Num(e.value, "%.5g") + " +/- " + Num(e.std_error, "%.2g"));
    }
    row.push_back(point.identification.verdict.usable ? "usable" : "NOT USABLE");
    rows.push_back(row);
  }
  report.AddTable(header, rows, "Each operating point's estimates and standard errors");
  report.AddParagraph(
      "Do the points share a phase's parameters? The joint fit of the phase over every log "
      "(shared) against the fits per point (separate), on the current's residual sums of "
      "squares over the same N samples: LR = N ln(SSE shared / SSE separate), chi-square with "
      "p (K - 1) degrees of freedom; AIC = N ln(SSE / N) + 2 k. Shared when p >= " +
      Num(kSharedPValue, "%g") + " and AIC shared <= AIC separate; a shared phase's family is "
      "the joint fit, constant across the procedure.");
  report.AddTable({"phase", "N", "SSE shared (A^2)", "SSE separate (A^2)", "LR", "dof", "p",
                   "AIC shared", "AIC separate", "verdict"},
                  {SharedRow("short circuit", family.short_circuit_shared),
                   SharedRow("arc", family.arc_shared)},
                  "The shared-parameters tests");
  for (int index = 0; index < kFamilyParameterCount; ++index) {
    const ParameterFamily& p = family.parameters[index];
    report.AddFigure(FamilyFigure(family, index),
                     std::string(FamilyParameterName(index)) +
                         " against the set-point: each operating point's estimate with its 95 % "
                         "interval (red), the family of degree " + std::to_string(p.degree) +
                         " with its 95 % band (blue; weighted residual chi^2 " +
                         Num(p.chi2, "%.3g") + " on " + std::to_string(p.dof) + " dof)");
  }
}

}  // namespace

HtmlReport IdentificationReport(const IdentificationResult& result,
                                const std::vector<WeldLog>& logs,
                                const IdentificationOptions& options) {
  const ModelIdentification& id = result.identification;
  HtmlReport report("gmaw-ident: the switched model identified from weld logs");
  report.AddParagraph(
      "Output-error identification of the paper's switched circuit (Problem 1): per "
      "phase, the model simulated from E_W over every segment of every log, its "
      "parameters and each segment's initial current fitted by Ceres, the uncertainty "
      "from the Jacobian at the optimum with the noise variance from the residuals.");
  std::vector<std::vector<std::string>> sources;
  for (const IdentificationSource& s : id.sources) {
    sources.push_back({s.path, std::to_string(s.samples), Num(s.rate_Hz / 1e3, "%.6g"),
                       std::to_string(s.short_circuits), std::to_string(s.arcs)});
  }
  report.AddTable({"log", "samples", "rate (kHz)", "short circuits", "arcs"}, sources, "Logs");
  report.AddParagraph("Known: L = " + Num(id.model.known.L_H * 1e6, "%.6g") + " uH, R_L = " +
                      Num(id.model.known.RL_ohm, "%.6g") + " ohm. Both phases: MSE " +
                      Num(id.mse_current_A2) + " A^2 (current), " + Num(id.mse_voltage_V2) +
                      " V^2 (joint voltage); the paper reports 436.79 A^2 and 10.59 V^2 "
                      "for its model on its experiment.");

  if (result.operating_points) {
    // The traces of the point nearest the centre, on its own logs and fit.
    const OperatingPointIdentification& centre =
        result.operating_points->points[result.operating_points->centre_point];
    IdentificationResult shown;
    shown.identification = centre.identification;
    std::vector<WeldLog> shown_logs;
    for (const std::size_t k : centre.log_indices) {
      if (k < logs.size()) shown_logs.push_back(logs[k]);
    }
    if (shown_logs.size() == centre.log_indices.size()) {
      ModelAgainstLog(report, shown, shown_logs, options,
                      " at the operating point " +
                          FormatSetPoint({result.operating_points->variable, centre.set_point}) +
                          " (its own fit)");
    }
  } else {
    ModelAgainstLog(report, result, logs, options, "");
  }
  if (!id.verdict.usable) {
    report.AddWarning("This fit must not be used (written with --accept-poor-fit): " +
                      id.verdict.Text());
  }
  if (!id.agreement.empty()) {
    report.AddHeading("Do the logs share one model?");
    report.AddParagraph(
        "Each log fitted alone and the joint model scored on it, per phase: LR = N "
        "ln(MSE joint / MSE alone), chi-square with as many degrees of freedom as the "
        "phase has parameters. A log disagrees when p < 0.001 and the joint model leaves "
        "more than twice the log's own residual power.");
    std::vector<std::vector<std::string>> rows;
    for (const LogAgreement& a : id.agreement) {
      for (const PhaseAgreement* p : {&a.short_circuit, &a.arc}) {
        rows.push_back({a.path, p == &a.short_circuit ? "short circuit" : "arc",
                        a.fitted_alone ? Num(p->mse_own_A2) : "-", Num(p->mse_joint_A2),
                        Num(p->lr_statistic, "%.3g"), Num(p->p_value, "%.2g"),
                        !a.fitted_alone ? "not tested" : p->agrees ? "agrees" : "DISAGREES"});
      }
    }
    report.AddTable({"log", "phase", "MSE alone (A^2)", "MSE joint (A^2)", "LR", "p",
                     "verdict"},
                    rows, "");
  }
  if (result.operating_points) FamilySection(report, *result.operating_points);
  PhaseSection(report, id.short_circuit);
  PhaseSection(report, id.arc);
  if (!result.validations.empty()) {
    report.AddHeading("Validation on logs not fitted");
    std::vector<std::vector<std::string>> rows;
    const bool at_set_points = result.operating_points.has_value() &&
                               result.validation_set_points.size() == result.validations.size();
    for (std::size_t k = 0; k < result.validations.size(); ++k) {
      const ModelValidation& v = result.validations[k];
      std::vector<std::string> row = {v.source.path};
      if (at_set_points) {
        row.push_back(FormatSetPoint(
            {result.operating_points->variable, result.validation_set_points[k]}));
      }
      for (const std::string& cell :
           {Num(v.mse_current_A2), Num(v.mse_voltage_V2),
            Num(v.short_circuit.nrmse_current_pct, "%.3g"), Num(v.arc.nrmse_current_pct, "%.3g")}) {
        row.push_back(cell);
      }
      rows.push_back(row);
    }
    std::vector<std::string> header = {"log"};
    if (at_set_points) header.push_back("set-point (the family there)");
    for (const char* name : {"MSE current (A^2)", "MSE voltage (V^2)", "NRMSE short circuit (%)",
                             "NRMSE arc (%)"}) {
      header.push_back(name);
    }
    report.AddTable(header, rows, "");
  }
  return report;
}

}  // namespace gmaw
