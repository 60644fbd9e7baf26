#include "gmaw/design/vrft_design.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <future>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/json_file.h"

namespace gmaw {
namespace {

using Json = nlohmann::ordered_json;


// f(short circuit) on a second thread and f(arc) on this one: the two
// phases' fits and designs are independent, and the results come back in
// the same order whichever finishes first (the short circuit's error
// first, as when they ran one after the other).
template <class F>
auto OnBothPhases(const F& f) -> std::array<decltype(f(Phase::kArc)), 2> {
  auto short_circuit = std::async(std::launch::async, f, Phase::kShortCircuit);
  std::optional<decltype(f(Phase::kArc))> arc;
  std::exception_ptr arc_error;
  try {
    arc = f(Phase::kArc);
  } catch (...) {
    arc_error = std::current_exception();
  }
  auto first = short_circuit.get();
  if (arc_error) std::rethrow_exception(arc_error);
  return {std::move(first), std::move(*arc)};
}

Json Vector(const Eigen::VectorXd& v) {
  Json j = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(JsonNumber(v(i)));
  return j;
}

}  // namespace

VrftPhaseSegments VrftSegmentsFromLogs(const std::vector<WeldLog>& logs, const ControlSpec& spec) {
  VrftPhaseSegments out;
  SegmentationOptions segmentation;
  segmentation.threshold_V = spec.switching.u_arc_threshold_V;
  for (const WeldLog& log : logs) {
    if (!log.Metadata("design_sha256").empty())
      throw InputError(log.path +
                       ": a closed-loop log (its metadata names the design that ran it): VRFT "
                       "needs an open-loop experiment, whose E_W does not depend on the "
                       "current's noise (the firmware's excitation build, or gmaw-sim "
                       "--excitation prbs)");
    if (!log.has_source_voltage() || !log.has_current() || !log.has_joint_voltage())
      throw InputError(log.path +
                       ": VRFT needs the source voltage E_W, the current and the joint "
                       "voltage (columns e_w_V, i_w_A, u_arc_V)");
    // A log from the reader knows its rate; one from the simulator, its clock.
    const double rate_Hz =
        log.rate_Hz > 0 ? log.rate_Hz
        : log.size() > 1 ? static_cast<double>(log.size() - 1) / (log.time_s[log.size() - 1] - log.time_s[0])
                         : 0.0;
    const double ratio = rate_Hz / spec.control_rate_Hz;
    const int m = static_cast<int>(std::lround(ratio));
    if (m < 1 || std::abs(ratio - m) > 1e-3 * m) {
      std::ostringstream s;
      s << log.path << ": its rate " << rate_Hz << " Hz is not a whole multiple of the "
        << "spec's control rate " << spec.control_rate_Hz
        << " Hz: VRFT tunes the PID at the rate it runs, from data at that rate (log the "
           "experiment at the control rate, or at a multiple of it)";
      throw InputError(s.str());
    }
    VrftLogSummary summary;
    summary.path = log.path;
    if (!log.path.empty()) summary.sha256 = Sha256OfFile(log.path);
    summary.rate_Hz = rate_Hz;
    summary.decimation = m;
    std::vector<bool> bad = SampleFlags(log.size(), log.current_saturated);
    const std::vector<bool> voltage_bad = SampleFlags(log.size(), log.voltage_saturated);
    for (std::size_t k = 0; k < bad.size(); ++k) bad[k] = bad[k] || voltage_bad[k];
    for (const SamplingGap& gap : log.gaps)
      if (gap.index < bad.size()) bad[gap.index] = true;
    for (const PhaseSegment& seg : SegmentPhases(log, segmentation)) {
      bool usable = true;
      for (std::size_t k = seg.begin; k < seg.end && usable; ++k) usable = !bad[k];
      if (!usable) {
        ++summary.segments_left_out;
        continue;
      }
      // Control periods [j m, (j + 1) m) wholly inside the segment.
      const std::size_t first = (seg.begin + static_cast<std::size_t>(m) - 1) / m;
      const std::size_t last = seg.end / m;  // exclusive
      VrftSegment s;
      for (std::size_t j = first; j < last; ++j) {
        double e_w = 0;
        for (int r = 0; r < m; ++r) e_w += log.e_w_V[j * m + static_cast<std::size_t>(r)];
        s.e_w_V.push_back(e_w / m);
        s.i_A.push_back(log.i_w_A[j * m]);
      }
      if (s.i_A.size() < 4) continue;
      if (seg.phase == Phase::kShortCircuit) {
        out.short_circuit.push_back(std::move(s));
        ++summary.short_circuit_segments;
      } else {
        out.arc.push_back(std::move(s));
        ++summary.arc_segments;
      }
    }
    out.logs.push_back(summary);
  }
  return out;
}

VrftDesign DesignVrft(const VrftPhaseSegments& segments, const ControlSpec& spec,
                      const VrftOptions& options) {
  VrftDesign design;
  design.options = options;
  design.logs = segments.logs;
  std::ostringstream message;
  bool meets = true;
  const auto fail = [&](const std::invalid_argument& e) {
    std::string logs;
    for (const auto& l : segments.logs) logs += (logs.empty() ? "" : ", ") + l.path;
    return InputError(logs + ": VRFT: " + e.what());
  };
  // Each phase's options: the spec's "vrft" section, when given, sets the
  // reference model.
  const auto options_for = [&](Phase phase) {
    VrftOptions phase_options = options;
    if (spec.vrft) {
      phase_options.reference_kind = spec.vrft->reference;
      phase_options.reference_settling_fraction = spec.vrft->settling_fraction;
      phase_options.max_auxiliary_delay = spec.vrft->max_delay_samples;
      const double b0 =
          phase == Phase::kShortCircuit ? spec.vrft->short_circuit_b0 : spec.vrft->arc_b0;
      if (std::isfinite(b0)) phase_options.reference_b0 = b0;
    }
    return phase_options;
  };
  // Both phases' auxiliary models first: a phase change is judged with the
  // other phase's (VrftPhaseOnset).
  VrftOptions phase_options[2] = {options_for(Phase::kShortCircuit), options_for(Phase::kArc)};
  const auto fit = [&](Phase phase) {
    const VrftOptions& o = phase_options[phase == Phase::kArc];
    if (segments.phase(phase).empty())
      throw std::invalid_argument(std::string("no ") + PhaseName(phase) + " segment in the logs");
    try {
      return FitVrftAuxiliaryModel(segments.phase(phase), o);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(PhaseName(phase)) + ": " + e.what());
    }
  };
  try {
    auto models = OnBothPhases(fit);
    phase_options[0].auxiliary = std::move(models[0]);
    phase_options[1].auxiliary = std::move(models[1]);
  } catch (const std::invalid_argument& e) {
    throw fail(e);
  }
  {
    // A long short circuit of the logs (their 90th percentile), for the
    // arc's onset: the longer the short circuit, the higher the current
    // at the re-ignition and the larger E_W's offset there.
    std::vector<std::size_t> lengths;
    for (const VrftSegment& s : segments.short_circuit) lengths.push_back(s.i_A.size());
    const std::size_t at = std::min(lengths.size() - 1, lengths.size() * 9 / 10);
    std::nth_element(lengths.begin(), lengths.begin() + static_cast<std::ptrdiff_t>(at),
                     lengths.end());
    const double short_circuit_s = static_cast<double>(lengths[at]) * spec.sample_time_s();
    for (Phase phase : {Phase::kShortCircuit, Phase::kArc})
      phase_options[phase == Phase::kArc].onset =
          VrftPhaseOnset(phase, *phase_options[0].auxiliary, *phase_options[1].auxiliary, spec,
                         short_circuit_s);
  }
  std::array<VrftPhaseResult, 2> results;
  try {
    results = OnBothPhases([&](Phase phase) {
      return DesignPhaseVrft(phase, segments.phase(phase), spec,
                             phase_options[phase == Phase::kArc]);
    });
  } catch (const std::invalid_argument& e) {
    throw fail(e);
  }
  for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    VrftPhaseResult result = std::move(results[phase == Phase::kArc]);
    if (const auto& onset = phase_options[phase == Phase::kArc].onset) result.onset = *onset;
    const double t_s = spec.phase(phase).settling_time_s;
    bool phase_meets = result.gains_valid && result.predicted_stable &&
                       result.predicted_settling_time_s <= t_s;
    if (options.estimator == VrftEstimator::kLeastSquares &&
        std::abs(result.least_squares_Kp_bias) > options.least_squares_bias_max)
      phase_meets = false;
    if (!(result.predicted_settling_time_s <= t_s))
      result.message += "; the loop predicted from the data settles later than the spec's " +
                        std::to_string(t_s * 1e6) + " us";
    if (result.onset && !(result.predicted_settling_after_switch_s <= t_s)) {
      phase_meets = false;
      result.message += "; after a phase change the loop predicted from the data settles "
                        "later than the spec's " + std::to_string(t_s * 1e6) + " us";
    }
    meets = meets && phase_meets;
    message << (phase == Phase::kArc ? "\n" : "") << result.message;
    (phase == Phase::kShortCircuit ? design.short_circuit : design.arc) = std::move(result);
  }
  design.meets_spec = meets;
  design.message = message.str();
  return design;
}

ExperimentPlan PlanExperiment(const std::vector<WeldLog>& logs, const VrftDesign& design,
                              double precision) {
  if (!(precision > 0 && precision < 1))
    throw InputError("--precision " + std::to_string(precision) + ": must lie in (0, 1)");
  ExperimentPlan plan;
  plan.precision = precision;
  double e_min = std::numeric_limits<double>::infinity(), e_max = -e_min, e_sum = 0;
  std::size_t samples = 0;
  std::size_t shortest_run = std::numeric_limits<std::size_t>::max();
  for (const WeldLog& log : logs) {
    if (log.size() < 2) continue;
    plan.duration_s += log.time_s[log.size() - 1] - log.time_s[0];
    plan.rate_Hz = log.rate_Hz;
    std::size_t run = 1;
    for (std::size_t k = 0; k < log.size(); ++k) {
      const double e = log.e_w_V[k];
      e_min = std::min(e_min, e);
      e_max = std::max(e_max, e);
      e_sum += e;
      ++samples;
      if (k == 0) continue;
      if (e == log.e_w_V[k - 1]) {
        ++run;
      } else {
        // A run that began at the log's start is not a whole bit.
        if (run != k) shortest_run = std::min(shortest_run, run);
        run = 1;
      }
    }
  }
  plan.amplitude_V = (e_max - e_min) / 2;
  plan.operating_point_V = samples > 0 ? e_sum / static_cast<double>(samples) : 0;
  plan.clock_samples =
      shortest_run == std::numeric_limits<std::size_t>::max() ? 0 : static_cast<int>(shortest_run);
  std::ostringstream m;
  m << "the logs: " << plan.duration_s << " s, E_W = " << plan.operating_point_V << " V +/- "
    << plan.amplitude_V << " V, a clock of " << plan.clock_samples << " samples at "
    << plan.rate_Hz << " Hz";
  for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    const VrftPhaseResult& r = design.phase(phase);
    ExperimentPlanPhase& p = phase == Phase::kShortCircuit ? plan.short_circuit : plan.arc;
    p.phase = phase;
    p.Kp_relative_error = r.Kp_relative_error;
    p.b_i_relative_error = r.b_i_relative_error;
    const double ratio = r.Kp_relative_error / precision;
    p.duration_needed_s = plan.duration_s * ratio * ratio;
    p.amplitude_needed_V = plan.amplitude_V * ratio;
    p.amplitude_feasible = p.amplitude_needed_V <= plan.operating_point_V;
    p.b_i_relative_error_at_plan = r.b_i_relative_error / std::max(ratio, 1e-12);
    m << "\n" << PhaseName(phase) << ": Kp to " << r.Kp_relative_error * 100
      << " % (standard error), b_i to " << r.b_i_relative_error * 100 << " %; " << precision * 100
      << " % on Kp needs " << p.duration_needed_s << " s of such logs at +/- " << plan.amplitude_V
      << " V, or +/- " << p.amplitude_needed_V << " V over " << plan.duration_s << " s"
      << (p.amplitude_feasible ? "" : " (more than E_0: not feasible)") << "; b_i would then be to "
      << p.b_i_relative_error_at_plan * 100 << " %";
  }
  plan.message = m.str();
  return plan;
}

Json VrftPhaseToJson(const VrftPhaseResult& r) {
  Json j;
  j["estimator"] = VrftEstimatorName(r.estimator);
  auto& ref = j["reference_model"];
  ref["kind"] = r.reference.kind;
  if (r.reference.kind == "integrator") {
    ref["form"] = "b0 q^(d+1) / (1 - q + b0 q^(d+1))";
    ref["b0"] = r.reference.b0;
  } else {
    ref["form"] = "n0 (1 - z_c q) q^(d+1) / ((1 - q)(1 - p q) + n0 (1 - z_c q) q^(d+1))";
    ref["p"] = r.reference.slow_pole;
    ref["n0"] = r.reference.n0;
    ref["z_c"] = r.reference.zero;
  }
  ref["d"] = r.computation_delay_samples;
  ref["loop_delay_samples"] = r.computation_delay_samples + r.auxiliary.delay_samples;
  ref["numerator_q"] = r.reference.numerator;
  ref["denominator_q"] = r.reference.denominator;
  ref["settling_time_s"] = JsonNumber(r.reference.settling_time_s);
  ref["disturbance_settling_time_s"] = JsonNumber(r.reference.disturbance_settling_time_s);
  j["segments"] = r.segments;
  j["rows"] = r.rows;
  j["transient_rows_per_segment"] = r.transient_rows_per_segment;
  j["a_d"] = r.a_d;
  j["theta"] = Vector(r.theta);
  j["theta_output_error"] = Vector(r.theta_output_error);
  j["theta_instrumental_variables"] = Vector(r.theta_instrumental);
  if (!r.instrumental_refinement.empty()) {
    // Only when the refinement was asked for: other designs keep their bytes.
    j["theta_basic_instrumental_variables"] = Vector(r.theta_basic_instrumental);
    j["instrumental_refinement"] = r.instrumental_refinement;
    j["instrumental_refinement_disagreement"] =
        JsonNumber(r.instrumental_refinement_disagreement);
  }
  j["theta_least_squares"] = Vector(r.theta_least_squares);
  j["least_squares_Kp_bias"] = JsonNumber(r.least_squares_Kp_bias);
  j["Kp_relative_standard_error"] = JsonNumber(r.Kp_relative_error);
  j["b_i_relative_standard_error"] = JsonNumber(r.b_i_relative_error);
  j["b_i_determined"] = r.b_i_determined;
  j["b_i_fixed"] = r.b_i_fixed;
  j["vrft_cost"] = JsonNumber(r.vrft_cost);
  j["auxiliary_model"]["order"] = r.auxiliary.order;
  j["auxiliary_model"]["delay_samples"] = r.auxiliary.delay_samples;
  j["auxiliary_model"]["a"] = r.auxiliary.a;
  j["auxiliary_model"]["b"] = r.auxiliary.b;
  j["auxiliary_model"]["simulation_rms_A"] = JsonNumber(r.auxiliary.simulation_rms_A);
  j["auxiliary_model"]["constant"] = JsonNumber(r.auxiliary.constant);
  j["predicted"]["stable"] = r.predicted_stable;
  j["predicted"]["model_reference_error"] = JsonNumber(r.predicted_model_reference_error);
  j["predicted"]["settling_time_s"] = JsonNumber(r.predicted_settling_time_s);
  j["predicted"]["disturbance_peak_A_per_V"] = JsonNumber(r.predicted_disturbance_peak_A);
  j["predicted"]["disturbance_settling_time_s"] = JsonNumber(r.predicted_disturbance_settling_s);
  j["predicted"]["settling_after_switch_s"] = JsonNumber(r.predicted_settling_after_switch_s);
  if (r.onset) {
    j["predicted"]["onset"]["current_A"] = JsonNumber(r.onset->current_A);
    j["predicted"]["onset"]["e_w_offset_V"] = JsonNumber(r.onset->e_w_offset_V);
  }
  j["message"] = r.message;
  return j;
}

Json VrftDesignToJson(const VrftDesign& design) {
  Json j;
  j["estimator"] = VrftEstimatorName(design.options.estimator);
  j["reference_settling_fraction"] = design.options.reference_settling_fraction;
  Json logs = Json::array();
  for (const VrftLogSummary& l : design.logs) {
    Json e;
    e["path"] = l.path;
    e["sha256"] = l.sha256;
    e["rate_Hz"] = l.rate_Hz;
    e["decimation"] = l.decimation;
    e["short_circuit_segments"] = l.short_circuit_segments;
    e["arc_segments"] = l.arc_segments;
    e["segments_left_out"] = l.segments_left_out;
    logs.push_back(e);
  }
  j["logs"] = logs;
  j["short_circuit"] = VrftPhaseToJson(design.short_circuit);
  j["arc"] = VrftPhaseToJson(design.arc);
  j["meets_spec_from_data"] = design.meets_spec;
  j["message"] = design.message;
  return j;
}

}  // namespace gmaw
