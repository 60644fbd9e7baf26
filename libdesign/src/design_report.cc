#include "gmaw/design/design_report.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "gmaw/design/loop_analysis.h"
#include "gmaw/design/plant_transfer_function.h"
#include "gmaw/design/root_locus.h"
#include "gmaw/design/settling_region.h"
#include "gmaw/design/time_response.h"

namespace gmaw {
namespace {

constexpr double kPi = std::numbers::pi;

std::string Fixed(double value, int precision = 4) {
  if (!std::isfinite(value)) return std::isnan(value) ? "-" : (value > 0 ? "inf" : "-inf");
  std::ostringstream out;
  out.precision(precision);
  out << value;
  return out.str();
}

std::string Us(double t_s) { return std::isfinite(t_s) ? Fixed(t_s * 1e6) + " us" : "never"; }

FigureSeries Series(std::string title, std::vector<double> x, std::vector<double> y,
                    std::string style) {
  FigureSeries s;
  s.title = std::move(title);
  s.x = std::move(x);
  s.y = std::move(y);
  s.style = std::move(style);
  return s;
}

FigureSeries PointsOf(std::string title, const std::vector<std::complex<double>>& points,
                      double scale, std::string style) {
  std::vector<double> x, y;
  for (const auto& p : points) {
    x.push_back(p.real() * scale);
    y.push_back(p.imag() * scale);
  }
  return Series(std::move(title), std::move(x), std::move(y), std::move(style));
}

FigureSeries Circle(std::string title, double radius, std::string style) {
  std::vector<double> x, y;
  for (int k = 0; k <= 360; ++k) {
    x.push_back(radius * std::cos(k * kPi / 180));
    y.push_back(radius * std::sin(k * kPi / 180));
  }
  return Series(std::move(title), std::move(x), std::move(y), std::move(style));
}

const LoopAnalysis& LoopOf(const PhaseDesign& d, DesignDomain domain) {
  return domain == DesignDomain::kDiscrete ? d.discrete_loop : d.continuous_loop;
}

// Bins of `values` (finite ones) over [lo, hi] for a "boxes" series.
FigureSeries Histogram(std::string title, const std::vector<double>& values, double lo,
                       double hi, int bins, std::string style) {
  std::vector<double> x, y(static_cast<std::size_t>(bins), 0.0);
  const double width = (hi - lo) / bins;
  for (int b = 0; b < bins; ++b) x.push_back(lo + (b + 0.5) * width);
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    const int b = std::clamp(static_cast<int>((v - lo) / width), 0, bins - 1);
    y[static_cast<std::size_t>(b)] += 1;
  }
  return Series(std::move(title), std::move(x), std::move(y), std::move(style));
}

}  // namespace

Figure RootLocusFigure(const ControllerDesign& design, Phase phase,
                       DesignDomain domain) {
  const PhaseDesign& d = design.phase(phase);
  PidGains shape = d.gains;
  shape.Kp = 1.0;
  const bool discrete = domain == DesignDomain::kDiscrete;
  const double T = design.spec.sample_time_s();
  const TransferFunction G =
      (discrete ? DiscretePhaseLoop(design.model, phase, shape, T,
                                    design.spec.computation_delay_samples)
                : ContinuousPhaseLoop(design.model, phase, shape))
          .OpenLoop();
  const RootLocus locus = ComputeRootLocus(G, d.gains.Kp / 1e3, d.gains.Kp * 1e3, 400);
  const LoopAnalysis& loop = LoopOf(d, domain);
  const SettlingRegion region{loop.spec.settling_time_s, loop.spec.settling_band};
  const double sigma = region.decay_rate_per_s();
  // s-plane in krad/s; the view spans the region's edge and the chosen
  // dominant poles (far poles, such as a derivative filter's, lie beyond).
  const double scale = discrete ? 1.0 : 1e-3;
  FigurePanel panel;
  panel.equal_axes = true;
  for (std::size_t b = 0; b < locus.branches.size(); ++b) {
    panel.series.push_back(PointsOf(b == 0 ? "locus over Kp" : "", locus.branches[b], scale,
                                    "lines lt 1 lw 1.2"));
  }
  panel.series.push_back(PointsOf("open-loop poles", locus.open_loop_poles, scale,
                                  "points lt 4 pt 2 ps 1.3"));
  panel.series.push_back(PointsOf("open-loop zeros", locus.open_loop_zeros, scale,
                                  "points lt 3 pt 6 ps 1.3"));
  panel.series.push_back(PointsOf("chosen poles, Kp = " + Fixed(d.gains.Kp), loop.closed_loop_poles,
                                  scale, "points lt 2 pt 7 ps 1.1"));
  if (!loop.pole_settling.cancelled_poles.empty()) {
    panel.series.push_back(PointsOf("cancelled by a zero (not dominant)",
                                    loop.pole_settling.cancelled_poles, scale,
                                    "points lc rgb '#6a1b9a' pt 4 ps 1.8"));
  }
  if (discrete) {
    const double r = region.z_radius(T);
    panel.series.push_back(Circle("unit circle", 1.0, "lines lc rgb '#777777' dt 2"));
    // MATLAB's convention: the forbidden region shaded, here |z| > r.
    panel.commands.push_back("set object 1 rect from -2,-2 to 2,2 fc rgb '#c62828' fs "
                             "transparent solid 0.10 noborder behind");
    panel.commands.push_back("set object 2 circle at 0,0 size " + Fixed(r, 9) +
                             " fc rgb '#ffffff' fs solid 1.0 noborder behind");
    panel.x_range = {-1.1, 1.1};
    panel.y_range = {-1.1, 1.1};
    panel.title = std::string(PhaseName(phase)) + ": z-plane at " +
                  Fixed(1 / T, 6) + " Hz, delay " +
                  std::to_string(design.spec.computation_delay_samples) +
                  " sample(s); forbidden (shaded) |z| > " + Fixed(r, 4);
    panel.x_label = "Re z";
    panel.y_label = "Im z";
  } else {
    double extent = 3 * sigma;
    for (const auto& p : loop.pole_settling.dominant_poles) {
      if (std::abs(p) < 30 * sigma) extent = std::max(extent, 1.3 * std::abs(p));
    }
    const double x = extent * scale;
    // MATLAB's convention: the forbidden region shaded, here Re s > -sigma.
    panel.commands.push_back("set object 1 rect from " + Fixed(-sigma * scale, 9) + "," +
                             Fixed(-1e3 * x, 9) + " to " + Fixed(1e3 * x, 9) + "," +
                             Fixed(1e3 * x, 9) +
                             " fc rgb '#c62828' fs transparent solid 0.10 noborder behind");
    panel.x_range = {-x, 0.15 * x};
    panel.y_range = {-0.6 * x, 0.6 * x};
    panel.title = std::string(PhaseName(phase)) + ": s-plane; forbidden (shaded) Re s > -" +
                  Fixed(sigma * 1e-3) + " krad/s";
    panel.x_label = "Re s (krad/s)";
    panel.y_label = "Im s (krad/s)";
  }
  Figure figure;
  figure.panels.push_back(panel);
  figure.width_px = 640;
  figure.panel_height_px = 560;
  return figure;
}

Figure ResponseFigure(const ControllerDesign& design, Phase phase) {
  const PhaseDesign& d = design.phase(phase);
  const PhaseSpec& spec = design.spec.phase(phase);
  const double duration = 4 * spec.settling_time_s;
  const TransferFunction continuous = ClosedLoop(d.continuous_loop.open_loop);
  const TransferFunction discrete = ClosedLoop(d.discrete_loop.open_loop);
  auto us = [](std::vector<double> t) {
    for (double& v : t) v *= 1e6;
    return t;
  };
  FigurePanel step;
  step.title = std::string(PhaseName(phase)) + ": step response, band " +
               Fixed(spec.settling_band * 100) + " %, settling asked " + Us(spec.settling_time_s);
  step.x_label = "time (us)";
  step.y_label = "i / i_ref";
  const TimeResponse sc = StepResponse(continuous, duration);
  const TimeResponse sd = StepResponse(discrete, duration);
  step.series.push_back(Series("continuous", us(sc.time_s), sc.output, "lines lt 1 lw 1.5"));
  step.series.push_back(Series("discrete (firmware)", us(sd.time_s), sd.output, "steps lt 2 lw 1.5"));
  for (double level : {1 - spec.settling_band, 1 + spec.settling_band}) {
    step.series.push_back(Series(level < 1 ? "band" : "", {0, duration * 1e6}, {level, level},
                                 "lines lc rgb '#777777' dt 2"));
  }
  step.commands.push_back("set arrow from " + Fixed(spec.settling_time_s * 1e6, 9) +
                          ", graph 0 to " + Fixed(spec.settling_time_s * 1e6, 9) +
                          ", graph 1 nohead lc rgb '#2e7d32' dt 2");
  FigurePanel ramp;
  ramp.title = std::string(PhaseName(phase)) + ": ramp response, alpha = " +
               Fixed(spec.ramp_A_per_s / 1e3) + " A/ms (error alpha/Kv = " +
               Fixed(d.discrete_loop.ramp_tracking_error_A) + " A)";
  ramp.x_label = "time (us)";
  ramp.y_label = "current change (A)";
  const TimeResponse rc = RampResponse(continuous, spec.ramp_A_per_s, duration);
  const TimeResponse rd = RampResponse(discrete, spec.ramp_A_per_s, duration);
  ramp.series.push_back(Series("reference", us(rc.time_s), rc.reference, "lines lc rgb '#777777' dt 2"));
  ramp.series.push_back(Series("continuous", us(rc.time_s), rc.output, "lines lt 1 lw 1.5"));
  ramp.series.push_back(Series("discrete (firmware)", us(rd.time_s), rd.output, "steps lt 2 lw 1.5"));
  ramp.commands.push_back(spec.ramp_A_per_s >= 0 ? "set key top left" : "set key bottom left");
  // The transient a phase change really starts: the E_W carried over is
  // off the new phase's equilibrium (phase_onset.h).
  const PhaseOnset& onset = d.discrete_loop.onset;
  FigurePanel change;
  change.title = std::string(PhaseName(phase)) + ": slope after a phase change at " +
                 Fixed(onset.current_A) + " A, E_W off by " + Fixed(onset.e_w_offset_V) + " V";
  change.x_label = "time (us)";
  change.y_label = "(dI/dt - alpha) / alpha (%)";
  auto percent = [](std::vector<double> v) {
    for (double& x : v) x *= 100;
    return v;
  };
  const TimeResponse hc = StepResponse(
      SwitchResponse(ContinuousPhaseLoop(design.model, phase, d.gains), spec, onset), duration);
  const TimeResponse hd = StepResponse(
      SwitchResponse(DiscretePhaseLoop(design.model, phase, d.gains, design.spec.sample_time_s(),
                                       design.spec.computation_delay_samples),
                     spec, onset),
      duration);
  change.series.push_back(Series("continuous", us(hc.time_s), percent(hc.output), "lines lt 1 lw 1.5"));
  change.series.push_back(
      Series("discrete (firmware)", us(hd.time_s), percent(hd.output), "steps lt 2 lw 1.5"));
  for (double level : {-spec.settling_band, spec.settling_band}) {
    change.series.push_back(Series(level < 0 ? "band" : "", {0, duration * 1e6},
                                   {100 * level, 100 * level}, "lines lc rgb '#777777' dt 2"));
  }
  change.commands = step.commands;
  Figure figure;
  figure.panels = {step, ramp, change};
  return figure;
}

double RampErrorAtEnd_A(const TransferFunction& closed_loop, double slope_A_per_s,
                        double duration_s) {
  const TimeResponse ramp = RampResponse(closed_loop, slope_A_per_s, duration_s);
  if (ramp.output.empty()) return std::numeric_limits<double>::quiet_NaN();
  return ramp.reference.back() - ramp.output.back();
}

Figure BodeFigure(const ControllerDesign& design, Phase phase) {
  const PhaseDesign& d = design.phase(phase);
  const double T = design.spec.sample_time_s();
  const double nyquist_rad_per_s = kPi / T;
  // Three decades below the gain crossover's order, up to Nyquist.
  const double w_min = nyquist_rad_per_s * 1e-4;
  constexpr int kPoints = 400;
  FigurePanel magnitude, phase_panel;
  for (const LoopAnalysis* loop : {&d.continuous_loop, &d.discrete_loop}) {
    std::vector<double> f_Hz, gain_dB, phase_deg;
    double unwrap = 0, previous = 0;
    for (int k = 0; k <= kPoints; ++k) {
      const double w = w_min * std::pow(nyquist_rad_per_s / w_min, k / double(kPoints));
      const std::complex<double> L = loop->open_loop.FrequencyResponse(w);
      double angle = std::arg(L) * 180 / kPi;
      if (k > 0) {
        while (angle + unwrap - previous > 180) unwrap -= 360;
        while (angle + unwrap - previous < -180) unwrap += 360;
      }
      previous = angle + unwrap;
      f_Hz.push_back(w / (2 * kPi));
      gain_dB.push_back(20 * std::log10(std::abs(L)));
      phase_deg.push_back(previous);
    }
    const bool discrete = loop->is_discrete();
    const std::string style = discrete ? "lines lt 2 lw 1.5" : "lines lt 1 lw 1.5 dt 2";
    const std::string name = discrete ? "discrete (firmware)" : "continuous";
    magnitude.series.push_back(Series(name, f_Hz, gain_dB, style));
    phase_panel.series.push_back(Series(name, f_Hz, phase_deg, style));
  }
  const StabilityMargins& m = d.discrete_loop.margins;
  const auto mark = [](FigurePanel& panel, double w, const std::string& colour) {
    if (!std::isfinite(w)) return;
    const std::string f = Fixed(w / (2 * kPi), 9);
    panel.commands.push_back("set arrow from " + f + ", graph 0 to " + f +
                             ", graph 1 nohead lc rgb '" + colour + "' dt 3");
  };
  for (FigurePanel* panel : {&magnitude, &phase_panel}) {
    panel->log_x = true;
    panel->x_range = std::pair{w_min / (2 * kPi), nyquist_rad_per_s / (2 * kPi)};
    panel->commands.push_back("set key bottom left");
    panel->x_label = "frequency (Hz)";
    mark(*panel, m.gain_crossover_rad_per_s, "#1565c0");
    mark(*panel, m.phase_crossover_rad_per_s, "#c62828");
  }
  magnitude.y_label = "|L| (dB)";
  magnitude.title = std::string(PhaseName(phase)) + ": Bode plot of the loop L = C G; gain margin " +
                    Fixed(m.gain_margin_dB, 3) + " dB (red: -180 deg crossing)";
  magnitude.series.push_back(Series("", {w_min / (2 * kPi), nyquist_rad_per_s / (2 * kPi)},
                                    {0, 0}, "lines lc rgb '#777777' dt 2"));
  phase_panel.y_label = "phase of L (deg)";
  phase_panel.title = "phase margin " + Fixed(m.phase_margin_deg, 3) +
                      " deg (blue: |L| = 0 dB crossing), Ms " + Fixed(m.peak_sensitivity, 3);
  phase_panel.series.push_back(Series("", {w_min / (2 * kPi), nyquist_rad_per_s / (2 * kPi)},
                                      {-180, -180}, "lines lc rgb '#777777' dt 2"));
  Figure figure;
  figure.panels = {magnitude, phase_panel};
  figure.panel_height_px = 260;
  return figure;
}

namespace {

// The phase's mean length in the design's closed-loop simulation (the
// spec's settling time x 20 when there is none): the span a ramp really
// lasts.
double TypicalPhaseDuration_s(const ControllerDesign& design, Phase phase) {
  if (design.closed_loop) {
    const WeldMetrics& metrics = design.closed_loop->results.metrics;
    const double ms = phase == Phase::kShortCircuit ? metrics.t_sc_mean_ms : metrics.t_arc_mean_ms;
    if (std::isfinite(ms) && ms > 0) return ms * 1e-3;
  }
  return 20 * design.spec.phase(phase).settling_time_s;
}

}  // namespace

void AddDesignSummary(HtmlReport& report, const ControllerDesign& design) {
  if (design.meets_spec) {
    report.AddParagraph("Verdict: the design meets its specification in the discrete loop the "
                        "firmware runs, in the switched closed loop and over the robustness set.");
  } else {
    report.AddWarning("Verdict: the design misses its specification (meets_spec false); "
                      "gmaw-codegen refuses it without --allow-miss.");
  }
  std::vector<std::vector<std::string>> gains, loops;
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const PhaseDesign& d = design.phase(p);
    const auto& c = p == Phase::kShortCircuit ? design.controller.short_circuit
                                              : design.controller.arc;
    gains.push_back({PhaseName(p), Fixed(d.gains.Kp), Us(d.gains.Ti_s), Us(d.gains.Td_s),
                     Fixed(d.gains.N), Fixed(c.pid.Kp, 6), Fixed(c.pid.b_i, 6),
                     Fixed(c.pid.a_d, 6), Fixed(c.pid.b_d, 6)});
    const LoopAnalysis& a = d.discrete_loop;
    const PhaseSpec& spec = design.spec.phase(p);
    const StepCharacteristics& step = d.step;
    const double phase_s = TypicalPhaseDuration_s(design, p);
    const auto asked = [](double bound, const std::string& text) {
      return std::isfinite(bound) ? " (at most " + text + ")" : std::string(" (not asked)");
    };
    loops.push_back({PhaseName(p),
                     Us(step.rise_time_s) + asked(spec.rise_time_max_s, Us(spec.rise_time_max_s)),
                     Fixed(100 * step.overshoot, 3) + " %" +
                         asked(spec.overshoot_max, Fixed(100 * spec.overshoot_max, 3) + " %"),
                     Us(a.settling_time_from_response_s) + " / " + Us(a.settling_time_after_switch_s),
                     Us(spec.settling_time_s),
                     Fixed(RampErrorAtEnd_A(ClosedLoop(a.open_loop), spec.ramp_A_per_s, phase_s), 3) +
                         " A after " + Fixed(phase_s * 1e3, 3) + " ms",
                     Fixed(a.margins.gain_margin_dB, 3), Fixed(a.margins.phase_margin_deg, 3),
                     Fixed(a.margins.peak_sensitivity, 3),
                     d.meets_spec ? "yes" : "NO"});
  }
  report.AddTable({"phase", "Kp (V/A)", "Ti", "Td", "N", "firmware Kp", "b_i", "a_d", "b_d"}, gains,
                  "the gains: standard form with filtered derivative, and the discrete "
                  "coefficients the firmware runs (" + std::string(controller::kDiscretisation) + ")");
  report.AddTable({"phase", "rise (10-90 %)", "overshoot", "settling: step / after a switch",
                   "asked", "ramp error at the phase's end", "GM (dB)", "PM (deg)", "Ms",
                   "meets the spec"},
                  loops,
                  "the discrete loop at " + Fixed(design.spec.control_rate_Hz, 8) +
                      " Hz with " + std::to_string(design.spec.computation_delay_samples) +
                      " sample(s) of delay: step-response characteristics against the spec, the "
                      "ramp's tracking error at the end of the phase's mean length in the closed "
                      "loop, margins");
}

Figure ClosedLoopTraceFigure(const ControllerDesign& design, double start_s,
                             double duration_s) {
  if (!design.closed_loop) {
    throw std::invalid_argument("ClosedLoopTraceFigure: the design has no closed-loop run");
  }
  const ClosedLoopSimulation& sim = *design.closed_loop;
  const std::vector<SwitchingInstant>& sw = sim.switches;
  if (start_s < 0) start_s = sw.size() > 1 ? sw[1].t_s : 0.0;
  if (duration_s <= 0) {
    duration_s = sw.size() > 7 ? sw[7].t_s - start_s : 0.04;
  }
  const WeldLog& log = sim.log;
  std::vector<double> t, ew, iw, ua;
  for (std::size_t k = 0; k < log.size(); ++k) {
    if (log.time_s[k] < start_s || log.time_s[k] > start_s + duration_s) continue;
    t.push_back(log.time_s[k] * 1e3);
    ew.push_back(log.e_w_V[k]);
    iw.push_back(log.i_w_A[k]);
    ua.push_back(log.u_arc_V[k]);
  }
  auto panel = [&](const std::string& title, const std::string& label,
                   const std::vector<double>& y) {
    FigurePanel p;
    p.title = title;
    p.x_label = "time (ms)";
    p.y_label = label;
    FigureSeries s;
    DecimateMinMax(t, y, 4000, &s.x, &s.y);
    s.style = "lines lt 1 lw 1";
    p.series.push_back(s);
    p.commands.push_back("unset key");
    return p;
  };
  Figure figure;
  figure.panels = {panel("source voltage E_W (controller output)", "E_W (V)", ew),
                   panel("weld current I_W (as the controller samples it)", "I_W (A)", iw),
                   panel("joint voltage U_{arc}", "U_{arc} (V)", ua)};
  figure.panel_height_px = 260;
  return figure;
}

Figure RobustnessHistogramFigure(const ControllerDesign& design) {
  if (!design.robustness) {
    throw std::invalid_argument("RobustnessHistogramFigure: the design has no robustness result");
  }
  const RobustnessResult& r = *design.robustness;
  FigurePanel settling;
  settling.title = "discrete-loop settling time over " + std::to_string(r.samples.size()) +
                   " models (+/-" + Fixed(r.options.perturbation * 100) + " %)";
  settling.x_label = "settling time / settling time asked (%)";
  settling.y_label = "models";
  FigurePanel didt;
  didt.title = "switched closed loop: dI/dt error";
  didt.x_label = "dI/dt error (%)";
  didt.y_label = "models";
  const char* styles[] = {"boxes lt 1 fs transparent solid 0.5", "boxes lt 2 fs transparent solid 0.5"};
  int k = 0;
  double err_max = 0.5;
  for (const RobustnessSample& s : r.samples) {
    for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
      if (std::isfinite(s.phase(p).didt_error)) err_max = std::max(err_max, std::abs(s.phase(p).didt_error) * 100);
    }
  }
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    std::vector<double> ratio, error;
    for (const RobustnessSample& s : r.samples) {
      ratio.push_back(100 * s.phase(p).settling_time_s / design.spec.phase(p).settling_time_s);
      error.push_back(100 * s.phase(p).didt_error);
    }
    settling.series.push_back(Histogram(PhaseName(p), ratio, 0, 150, 30, styles[k]));
    didt.series.push_back(Histogram(PhaseName(p), error, -1.1 * err_max, 1.1 * err_max, 30, styles[k]));
    ++k;
  }
  settling.commands.push_back("set arrow from 100, graph 0 to 100, graph 1 nohead lc rgb '#2e7d32' dt 2");
  settling.x_range = {0, 150};
  Figure figure;
  figure.panels = {settling, didt};
  figure.panel_height_px = 280;
  return figure;
}

namespace {

std::vector<std::string> ScenarioRow(const ScenarioResult& r) {
  return {r.scenario.name, ScenarioKindName(r.scenario.kind), r.stable ? "yes" : "NO",
          Fixed(r.peak_sensitivity, 3), Fixed(r.phase_margin_deg, 3), Us(r.settling_time_s),
          Fixed(100 * r.ramp_rate_error, 3), r.passes ? "passes" : "FAILS"};
}

// The scenarios of design_scenarios.h: the worst of each phase, then every
// one; with --robust, the nominal design beside the robust one.
void AddScenarioTables(HtmlReport& report, const ControllerDesign& design) {
  if (design.short_circuit.scenarios.results.empty() && design.arc.scenarios.results.empty()) {
    return;
  }
  report.AddHeading("Unmodelled dynamics: the scenarios");
  const ScenarioSpec& c = design.spec.scenarios;
  const std::string bounds = "a scenario passes when its loop is stable, Ms <= " +
                             Fixed(c.peak_sensitivity_max, 3) + ", it settles within " +
                             Fixed(c.settling_time_factor_max, 3) +
                             " times the spec's time and its ramp error is within " +
                             Fixed(100 * c.ramp_rate_error_max, 3) + " %";
  const std::vector<std::string> header = {"scenario", "kind",        "stable",   "Ms",
                                           "PM (deg)", "settling",    "ramp error (%)",
                                           "verdict"};
  std::vector<std::vector<std::string>> worst;
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const PhaseScenarios& s = design.phase(p).scenarios;
    if (s.results.empty()) continue;
    std::vector<std::string> row = ScenarioRow(s.results[s.worst]);
    row.insert(row.begin(), std::string(PhaseName(p)) + " (" +
                                std::to_string(s.results.size() - s.failing) + " of " +
                                std::to_string(s.results.size()) + " pass)");
    worst.push_back(row);
  }
  std::vector<std::string> worst_header = header;
  worst_header.insert(worst_header.begin(), "phase");
  report.AddTable(worst_header, worst, "the worst scenario of each phase; " + bounds);
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const PhaseScenarios& s = design.phase(p).scenarios;
    std::vector<std::vector<std::string>> rows;
    for (const ScenarioResult& r : s.results) rows.push_back(ScenarioRow(r));
    report.AddTable(header, rows, std::string("every scenario of the ") + PhaseName(p));
  }
  if (!design.nominal) return;
  report.AddHeading("Robust design beside the nominal one");
  std::vector<std::vector<std::string>> rows;
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const RobustPhaseSearch& search = design.nominal->search(p);
    for (const PhaseDesign* d : {&design.nominal->phase(p), &design.phase(p)}) {
      const bool nominal = d == &design.nominal->phase(p);
      const PhaseScenarios& s = d->scenarios;
      const LoopAnalysis& z = d->discrete_loop;
      rows.push_back(
          {PhaseName(p), nominal ? "nominal" : "robust", Fixed(d->gains.Kp), Fixed(d->gains.Ti_s),
           Fixed(d->gains.Td_s), Fixed(d->gains.N),
           Us(std::max(z.settling_time_from_response_s, z.settling_time_after_switch_s)),
           Fixed(z.margins.peak_sensitivity, 3), Fixed(z.margins.phase_margin_deg, 3),
           std::to_string(s.results.size() - s.failing) + " of " + std::to_string(s.results.size()),
           s.results.empty() ? "-" : s.results[s.worst].scenario.name,
           search.evaluations == 0 ? "-" : Fixed(nominal ? search.start_cost : search.cost, 3),
           d->meets_spec ? "meets" : "misses"});
    }
  }
  report.AddTable({"phase", "design", "Kp (V/A)", "Ti (s)", "Td (s)", "N", "settling (discrete)",
                   "Ms", "PM (deg)", "scenarios passing", "worst scenario", "worst case J",
                   "phase spec"},
                  rows,
                  "the minimax J (robust_design.h) is 1 or less when the nominal loop settles "
                  "with the design's margin and every scenario passes; the nominal design was " +
                      std::string(design.nominal->meets_spec ? "meeting" : "missing") +
                      " its whole spec");
}

}  // namespace

HtmlReport DesignReport(const ControllerDesign& design, const DesignSources& sources) {
  HtmlReport report("gmaw-design: switched PID current controller");
  report.AddHeading("Summary");
  AddDesignSummary(report, design);
  report.AddCode(design.message);
  report.AddTable({"input", "path", "sha256"},
                  {{"model", sources.model_path, sources.model_sha256},
                   {"spec", sources.spec_path, sources.spec_sha256}});
  report.AddParagraph("Control rate " + Fixed(design.spec.control_rate_Hz, 8) +
                      " Hz, computation delay " +
                      std::to_string(design.spec.computation_delay_samples) +
                      " sample(s), E_W limited to [" + Fixed(design.spec.e_w_min_V) + ", " +
                      Fixed(design.spec.e_w_max_V) + "] V. Controller: " +
                      controller::kDiscretisation + " (the controller core); plant: "
                      "zero-order hold, exact.");
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const PhaseDesign& d = design.phase(p);
    report.AddHeading(std::string("Phase: ") + PhaseName(p));
    double w_a = 0, w_b = 0;
    ZerosOfGains(d.gains, &w_a, &w_b);
    report.AddTable(
        {"Kp (V/A)", "Ti (s)", "Td (s)", "N", "Kp (1 + N) (V/A)", "zeros (rad/s)", "method"},
        {{Fixed(d.gains.Kp), Fixed(d.gains.Ti_s), Fixed(d.gains.Td_s), Fixed(d.gains.N),
          Fixed(d.gains.Kp * (1 + d.gains.N)), "-" + Fixed(w_a) + ", -" + Fixed(w_b), d.method}},
        "gains (standard form with filtered derivative)");
    std::vector<std::vector<std::string>> rows;
    for (const LoopAnalysis* a : {&d.continuous_loop, &d.discrete_loop}) {
      rows.push_back({a->is_discrete() ? "discrete (firmware)" : "continuous",
                      a->stable ? "yes" : "NO", Us(a->pole_settling.settling_time_s),
                      Us(a->settling_time_from_response_s), Us(a->spec.settling_time_s),
                      Fixed(a->ramp_tracking_error_A), Fixed(a->margins.gain_margin_dB),
                      Fixed(a->margins.phase_margin_deg), Fixed(a->margins.peak_sensitivity)});
    }
    report.AddTable({"loop", "stable", "settling (poles)", "settling (response)", "asked",
                     "ramp error (A)", "GM (dB)", "PM (deg)", "Ms"},
                    rows, d.message);
    report.AddFigure(RootLocusFigure(design, p, DesignDomain::kContinuous),
                     "root locus over Kp at the chosen zeros and N (s-plane)");
    report.AddFigure(RootLocusFigure(design, p, DesignDomain::kDiscrete),
                     "root locus of the sampled, delayed loop (z-plane)");
    report.AddFigure(BodeFigure(design, p), "Bode plot of the loop, margins marked");
    report.AddFigure(ResponseFigure(design, p),
                     "step and ramp responses, and the slope after a phase change");
  }
  AddScenarioTables(report, design);
  if (design.closed_loop) {
    report.AddHeading("Switched closed loop");
    const ClosedLoopResults& r = design.closed_loop->results;
    std::vector<std::vector<std::string>> rows;
    for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
      const ClosedLoopPhaseResult& ph = r.phase(p);
      const ClosedLoopPhaseResult& clean = design.noise_free_closed_loop->results.phase(p);
      rows.push_back({PhaseName(p), std::to_string(ph.phases), Fixed(ph.target_didt_A_per_s / 1e3),
                      Fixed(ph.didt_A_per_s / 1e3), Fixed(ph.didt_error * 100),
                      Fixed(ph.true_didt_error * 100),
                      std::to_string(clean.settled) + " of " + std::to_string(clean.phases),
                      Us(clean.settling_time_mean_s), Us(clean.settling_time_max_s)});
    }
    report.AddTable({"phase", "phases", "target (A/ms)", "dI/dt (A/ms)", "error (%)",
                     "true error (%)", "settled (no noise)", "settling mean", "settling max"},
                    rows,
                    "time at the E_W limits " + Fixed(r.fraction_at_limits * 100) +
                        " % of the steps; peak current " + Fixed(r.peak_current_A) + " A");
    const LoopHealthSpec& h = design.spec.loop_health;
    std::vector<std::vector<std::string>> health;
    for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
      const ClosedLoopPhaseResult& ph = r.phase(p);
      const ClosedLoopPhaseResult& clean = design.noise_free_closed_loop->results.phase(p);
      health.push_back({PhaseName(p), Fixed(ph.ramp_error_sd * 100),
                        Fixed(clean.oscillation_rms_A, 3),
                        clean.oscillation_rms_A >= 0.1 * h.oscillation_rms_max_A
                            ? Fixed(clean.oscillation_frequency_Hz, 0)
                            : std::string("-"),
                        Us(ph.detection_delay_p95_s),
                        Us(std::max(ph.detection_delay_max_s, clean.detection_delay_max_s))});
    }
    report.AddTable({"phase", "ramp error spread (%)", "oscillation, no noise (A rms)",
                     "its frequency (Hz)", "detector latency, 95 %", "detector latency, max"},
                    health,
                    "loop health, against the spec's loop_health: spread at most " +
                        Fixed(h.ramp_error_spread_max * 100) + " %, oscillation at most " +
                        Fixed(h.oscillation_rms_max_A, 3) + " A rms, latency at most " +
                        Us(h.detection_latency_max_s) + ", E_W at its limits at most " +
                        Fixed(h.e_w_limit_fraction_max * 100) + " % of the steps");
    report.AddFigure(ClosedLoopTraceFigure(design),
                     "E_W, I_W and U_arc over a few cycles (cf. the paper's figure 35)");
  }
  if (design.robustness) {
    report.AddHeading("Robustness");
    const RobustnessResult& r = *design.robustness;
    std::vector<std::vector<std::string>> rows;
    for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
      const RobustnessPhaseSummary& s = r.phase(p);
      rows.push_back({PhaseName(p), std::to_string(s.unstable), Us(s.worst_settling_time_s),
                      std::to_string(s.meeting_settling), Fixed(s.worst_peak_sensitivity),
                      Fixed(s.worst_didt_error * 100), Us(s.worst_switch_settling_s),
                      std::to_string(s.models_missing_detections)});
    }
    report.AddTable({"phase", "unstable", "worst settling", "models meeting it", "worst Ms",
                     "worst dI/dt error (%)", "worst settling after a switch",
                     "models missing onsets"},
                    rows, std::to_string(r.samples.size()) + " models");
    report.AddFigure(RobustnessHistogramFigure(design), "Monte Carlo histograms");
  }
  return report;
}

void WriteDesignReport(const std::string& path, const ControllerDesign& design,
                       const DesignSources& sources) {
  DesignReport(design, sources).Write(path);
}

// The VRFT section of the report: the gains and what the data say of them,
// beside the model-based design when there is one.
void AddVrftSection(HtmlReport& report, const VrftDesign& vrft,
                    const ControllerDesign* verified, const ControllerDesign* model_based) {
  report.AddHeading("Data-driven design (VRFT)");
  report.AddParagraph(
      "Each phase's PID tuned by Virtual Reference Feedback Tuning from the open-loop logs, "
      "with no model: the reference model T_d = b0 / (z^(d+1) - z^d + b0), the estimator " +
      std::string(VrftEstimatorName(vrft.options.estimator)) +
      " (docs/vrft.md). Predicted: the loop closed with the data's own auxiliary model.");
  auto number = [](double v, double scale, int digits) {
    if (!std::isfinite(v)) return std::string("never");
    char text[64];
    std::snprintf(text, sizeof text, "%.*g", digits, v * scale);
    return std::string(text);
  };
  std::vector<std::vector<std::string>> rows;
  for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    const VrftPhaseResult& r = vrft.phase(phase);
    rows.push_back({PhaseName(phase), number(r.gains.Kp, 1, 4), number(r.gains.Ti_s, 1e6, 4),
                    number(r.gains.Td_s, 1e6, 4), number(r.Kp_relative_error, 100, 2),
                    number(r.b_i_relative_error, 100, 2), number(r.least_squares_Kp_bias, 100, 3),
                    std::to_string(r.segments) + " / " + std::to_string(r.transient_rows_per_segment),
                    number(r.reference_settling_time_s, 1e6, 4),
                    number(r.predicted_settling_time_s, 1e6, 4),
                    number(r.predicted_model_reference_error, 1, 3),
                    number(r.predicted_disturbance_settling_s, 1e6, 4)});
  }
  report.AddTable({"phase", "Kp (V/A)", "Ti (us)", "Td (us)", "Kp s.e. (%)", "b_i s.e. (%)",
                   "least-squares Kp bias (%)", "segments / transient rows dropped",
                   "T_d settles (us)", "predicted settling (us)", "model-reference error",
                   "1 V E_W step settles (us)"},
                  rows);
  if (verified == nullptr) {
    report.AddWarning(
        "No model was given: these gains are judged from the data alone, not in the switched "
        "closed loop; gmaw-codegen does not take them (give --model).");
    return;
  }
  std::vector<std::vector<std::string>> side;
  for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    for (const ControllerDesign* d : {verified, model_based}) {
      if (d == nullptr) continue;
      const PhaseDesign& p = d->phase(phase);
      const double T = d->spec.sample_time_s();
      const DisturbanceResponse disturbance = StepDisturbanceResponse(
          SampledPlantTransferFunction(d->model, phase, T), p.gains,
          d->spec.computation_delay_samples, d->spec.phase(phase).settling_band);
      std::string didt = "-";
      if (d->closed_loop) {
        const auto& results = d->closed_loop->results;
        const double error = phase == Phase::kShortCircuit ? results.short_circuit.didt_error
                                                             : results.arc.didt_error;
        didt = number(error, 100, 3);
      }
      side.push_back({PhaseName(phase), d == verified ? "VRFT" : "model-based",
                      number(p.gains.Kp, 1, 4), number(p.gains.Ti_s, 1e6, 4),
                      number(p.gains.Td_s, 1e6, 4),
                      number(p.discrete_loop.settling_time_from_response_s, 1e6, 4),
                      number(p.discrete_loop.margins.peak_sensitivity, 1, 3), didt,
                      number(disturbance.settling_time_s, 1e6, 4),
                      p.meets_spec ? "yes" : "no"});
    }
  }
  report.AddTable({"phase", "design", "Kp (V/A)", "Ti (us)", "Td (us)",
                   "discrete settling (us)", "Ms", "switched-loop dI/dt error (%)",
                   "1 V E_W step settles (us)", "meets spec"},
                  side);
}


Figure ScheduleGainsFigure(const ScheduleDesign& schedule, Phase phase) {
  const std::string unit = SetPointUnit(schedule.variable);
  Figure figure;
  FigurePanel kp, ti, td;
  kp.title = std::string(PhaseName(phase)) + ": the schedule's gains against the set-point";
  for (FigurePanel* panel : {&kp, &ti, &td}) {
    panel->x_label = std::string("set-point (") + unit + ")";
  }
  kp.y_label = "Kp (V/A)";
  ti.y_label = "Ti (us)";
  td.y_label = "Td (us)";
  FigureSeries grid_kp{"grid points (designed)", {}, {}, "linespoints lw 1.5 pt 7 ps 0.9"};
  FigureSeries grid_ti = grid_kp, grid_td = grid_kp;
  for (const SchedulePoint& point : schedule.points) {
    const PidGains& g = point.design.phase(phase).gains;
    grid_kp.x.push_back(point.set_point);
    grid_kp.y.push_back(g.Kp);
    grid_ti.x.push_back(point.set_point);
    grid_ti.y.push_back(g.Ti_s * 1e6);
    grid_td.x.push_back(point.set_point);
    grid_td.y.push_back(g.Td_s * 1e6);
  }
  FigureSeries pass{"between, meets the spec", {}, {}, "points pt 6 ps 1.1"};
  FigureSeries miss{"between, misses", {}, {}, "points pt 2 ps 1.4 lw 2"};
  FigureSeries pass_ti = pass, pass_td = pass, miss_ti = miss, miss_td = miss;
  for (const BetweenCheck& check : schedule.between) {
    const BetweenPhaseCheck& c = check.phase(phase);
    const bool ok = c.meets_spec;
    FigureSeries& a = ok ? pass : miss;
    FigureSeries& b = ok ? pass_ti : miss_ti;
    FigureSeries& d = ok ? pass_td : miss_td;
    a.x.push_back(check.set_point);
    a.y.push_back(c.gains.Kp);
    b.x.push_back(check.set_point);
    b.y.push_back(c.gains.Ti_s * 1e6);
    d.x.push_back(check.set_point);
    d.y.push_back(c.gains.Td_s * 1e6);
  }
  kp.series = {grid_kp, pass, miss};
  ti.series = {grid_ti, pass_ti, miss_ti};
  td.series = {grid_td, pass_td, miss_td};
  for (FigurePanel* panel : {&kp, &ti, &td}) {
    std::vector<FigureSeries> kept;
    for (FigureSeries& series : panel->series) {
      if (!series.x.empty()) kept.push_back(std::move(series));
    }
    panel->series = std::move(kept);
  }
  figure.panels = {kp, ti, td};
  figure.panel_height_px = 240;
  return figure;
}

Figure ScheduleRampFigure(const ScheduleDesign& schedule) {
  if (!schedule.ramp) throw std::invalid_argument("ScheduleRampFigure: the schedule has no ramp");
  const ScheduleRamp& ramp = *schedule.ramp;
  FigurePanel panel;
  panel.title = "dI/dt along the set-point ramp, per window of the ramp";
  panel.x_label = std::string("set-point at the window's middle (") +
                  SetPointUnit(schedule.variable) + ")";
  panel.y_label = "dI/dt error (%)";
  for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    const int p = phase == Phase::kShortCircuit ? 0 : 1;
    FigureSeries series{PhaseName(phase), {}, {}, "linespoints lw 1.5 pt 7 ps 0.8"};
    for (const RampWindow& w : ramp.windows) {
      if (!std::isfinite(w.didt_error[p])) continue;
      series.x.push_back(0.5 * (w.set_point_start + w.set_point_end));
      series.y.push_back(w.didt_error[p] * 100);
    }
    if (!series.x.empty()) panel.series.push_back(std::move(series));
  }
  for (const double sign : {1.0, -1.0}) {
    panel.series.push_back({sign > 0 ? "tolerance" : "",
                            {ramp.from, ramp.to},
                            {sign * ramp.didt_tolerance * 100, sign * ramp.didt_tolerance * 100},
                            "lines lw 1 dt 2 lc rgb '#c62828'"});
  }
  Figure figure;
  figure.panels = {panel};
  return figure;
}

void AddScheduleSection(HtmlReport& report, const ScheduleDesign& schedule) {
  const std::string unit = SetPointUnit(schedule.variable);
  report.AddHeading("Gain schedule over the set-point");
  report.AddParagraph(
      "The controller designed at each grid point on the model family's model there; between "
      "the points the firmware runs the linear interpolation of every coefficient "
      "(gain_schedule.h), judged here with the very float coefficients on the family's model "
      "at that set-point; and the ramp of the set-point over the family's range in the "
      "switched closed loop, the plant following the set-point and the controller the "
      "firmware's scheduled one. The top of this report is the design at the grid point "
      "nearest the family's centre.");
  if (!schedule.meets_spec) report.AddWarning(schedule.message);
  auto us = [](double v) {
    if (!std::isfinite(v)) return std::string("never");
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", v * 1e6);
    return std::string(text);
  };
  auto fixed = [](double v, const char* format) {
    if (!std::isfinite(v)) return std::string("-");
    char text[32];
    std::snprintf(text, sizeof text, format, v);
    return std::string(text);
  };
  std::vector<std::vector<std::string>> points;
  for (const SchedulePoint& point : schedule.points) {
    const ControllerDesign& d = point.design;
    std::vector<std::string> row = {fixed(point.set_point, "%g")};
    for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
      const PhaseDesign& p = d.phase(phase);
      row.push_back(fixed(p.gains.Kp, "%.4g"));
      row.push_back(us(std::max(p.discrete_loop.settling_time_from_response_s,
                                p.discrete_loop.settling_time_after_switch_s)));
      row.push_back(d.closed_loop ? fixed(d.closed_loop->results.phase(phase).didt_error * 100,
                                          "%.2f")
                                  : "-");
    }
    row.push_back(d.meets_spec ? "yes" : "no");
    points.push_back(std::move(row));
  }
  report.AddTable({"set-point (" + unit + ")", "short circuit Kp", "short circuit settles (us)",
                   "short circuit dI/dt error (%)", "arc Kp", "arc settles (us)",
                   "arc dI/dt error (%)", "meets spec"},
                  points);
  std::vector<std::vector<std::string>> between;
  for (const BetweenCheck& check : schedule.between) {
    between.push_back({fixed(check.set_point, "%g"), fixed(check.weight, "%g"),
                       us(check.short_circuit.settling_time_s),
                       fixed(check.short_circuit.peak_sensitivity, "%.3f"),
                       us(check.arc.settling_time_s), fixed(check.arc.peak_sensitivity, "%.3f"),
                       check.meets_spec ? "yes" : "no"});
  }
  report.AddTable({"set-point (" + unit + ")", "w", "short circuit settles (us)",
                   "short circuit Ms", "arc settles (us)", "arc Ms", "meets spec"},
                  between);
  for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    report.AddFigure(ScheduleGainsFigure(schedule, phase),
                     std::string(PhaseName(phase)) +
                         ": Kp, Ti and Td against the set-point; the grid points' designs "
                         "joined, the interpolated coefficients' gains between them marked by "
                         "their check");
  }
  if (schedule.ramp) {
    report.AddParagraph(schedule.ramp->message);
    report.AddFigure(ScheduleRampFigure(schedule),
                     "dI/dt error per phase (gmaw-metrics on the log) in each window of the "
                     "ramp, against the tolerance");
  }
}

}  // namespace gmaw
