#pragma once
// The weld in closed loop: the firmware's controller core
// (gmaw/controller/switched_current_controller.h, the very code the
// STM32F407 runs) driving the exact switched plant (switched_plant.h),
// whose phases are switched by a metal-transfer model (metal_transfer.h),
// through the acquisition's noise and ADC (acquisition.h). The plant is
// any WeldPlant (weld_plant.h): the switched circuit with its metal
// transfer (CircuitWeldPlant, the model's overload below) or the physical
// process (physical_process.h); the controller's ADC samples what the
// plant's sensors give out.
//
// The loop, per control period [t_k, t_k+1), t_k = k / control_rate_Hz:
//   1. the controller's ADC samples the plant at t_k: i_k = Q_I(i(t_k) +
//      n_I), u_k = Q_U(u_arc(t_k) + n_U), as in the open-loop log;
//   2. the controller steps: E_W,cmd,k = Step(i_k, u_k);
//   3. the source applies E_W,k = E_W,cmd,k-d over [t_k, t_k+1), d the
//      computation delay in samples (E_W,cmd before the first step: the
//      initial E_W), held constant (zero-order hold);
//   4. the plant is advanced exactly (matrix exponential) over the period
//      in `plant_substeps` equal steps, and the transfer along the current
//      after each; a phase end inside a step is placed exactly: the plant
//      is re-advanced to that instant, switched (current continuous, v_c =
//      0 at a short-circuit onset), and the rest of the step is done in
//      the new phase.
// The run starts at a re-ignition (t = 0, arc) at `initial_current_A` with
// E_W at the arc's steady voltage for it, E_ac + (R_L + R_arc) i, and the
// controller reset to the arc with that E_W: the first arc is whole.
//
// The log is what the firmware sees: its samples i_k, u_k at every
// `control_rate_Hz / log_rate_Hz`-th period (the log rate must divide the
// control rate), and with each the mean of the E_W,k applied over the log
// interval that begins there. The mean, not the E_W of that one period: a
// log slower than the loop that point-sampled E_W would hold a source
// voltage the plant never saw, and a model fitted to it would be wrong
// (the identification reads E_W as held over each log interval).
//
// Results, judged on the phases that begin and end inside the run:
// - dI/dt per phase: gmaw-metrics' measure (weld_metrics.h, INTERFACES.md)
//   of the log, as an acquisition system would see it; and the same
//   definition applied to the true current at the control instants over
//   the exact phases ("true"), free of noise and of the segmentation.
// - Settling after each switch: the time from the true switching instant
//   to the first control instant t_j after which every window of
//   `settling_window_s` starting at or after t_j, inside the phase's ramp,
//   has the least-squares slope of the true current within
//   `settling_band` of alpha. The ramp lasts to the phase's end, in the arc
//   to the instant the controller's reference reaches its floor. A window
//   rather than the slope between two samples, so that the ripple the ADC's
//   quantisation feeds back (0.5 A codes times Kp) is averaged out. A phase
//   whose last window is out of the band is unsettled. With measurement
//   noise the loop feeds the noise back into the current, and few single
//   phases settle within a 5 % band of the slope; so also the settling of
//   the mean response: the phases of a kind aligned at their first sample,
//   their current's increments averaged over the phases that reach each
//   sample and summed (the noise falls as 1/sqrt(phases)), judged
//   the same way over the samples that half the phases reach, from the
//   mean switching instant. To see the transient without noise, set the
//   noise to zero and adc_bits to 0.
// - Time at the E_W limits (the controller's output at E_min or E_max),
//   the peak of the true current.
// - The phase detector against the truth: for each true switch, the delay
//   until the controller entered the new phase; missed when it had not by
//   the next true switch; late when the delay exceeds `late_detection_s`;
//   false detections (a phase change with no true switch to follow).
//
// Determinism: the transfer and the noise draw from the streams of the
// open-loop simulator (StreamSeed(seed, 1) and (seed, 2)), so the same
// seed gives the same droplet draws as gmaw-sim in open loop, and the same
// inputs give the same log bytes on every machine.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "gmaw/controller/switched_current_controller.h"
#include "gmaw/design/controller_config.h"
#include "gmaw/sim/acquisition.h"
#include "gmaw/model/circuit_model.h"
#include "gmaw/sim/metal_transfer.h"
#include "gmaw/sim/process_simulator.h"
#include "gmaw/sim/weld_plant.h"
#include "gmaw/log/weld_log.h"
#include "gmaw/log/weld_metrics.h"

namespace gmaw {

struct ClosedLoopOptions {
  double duration_s = 1.0;
  std::uint64_t seed = 1;
  MetalTransferOptions transfer;
  // The controller's ADC and the noise on what it measures; rate_Hz is not
  // used (the ADC runs at the controller's rate).
  AcquisitionOptions acquisition;
  double log_rate_Hz = 50000;  // the paper's 50 kHz; must divide the control rate
  // The *ToFiles runs below, which learn the control rate from the design:
  // take log_rate_Hz as a wish, logged at ClosedLoopLogRate_Hz of it (a
  // tool whose user gave no rate: every step at 90 kHz, every second at
  // 100 kHz).
  bool log_rate_follows_control = false;
  // Plant and transfer steps per control period: the plant is exact for
  // any step under the hold, the finer steps serve the transfer's
  // integrals and the peak current between samples.
  int plant_substeps = 4;
  double initial_current_A = 250;  // at the first re-ignition, t = 0
  double settling_band = 0.05;     // of the ramp's slope
  double settling_window_s = 50e-6;  // five samples at 100 kHz
  double late_detection_s = 50e-6;
  // Extra `# key: value` lines for the log.
  std::vector<std::pair<std::string, std::string>> metadata;

  // Throws std::invalid_argument naming the value unless duration_s > 0,
  // log_rate_Hz > 0, plant_substeps >= 1, initial_current_A >= 0,
  // settling_band in (0, 1), settling_window_s > 0, late_detection_s > 0,
  // all finite, and the transfer and acquisition options are valid.
  void Validate() const;
};

struct ClosedLoopPhaseResult {
  std::size_t phases = 0;            // complete phases in the truth
  double target_didt_A_per_s = 0;    // alpha of the controller's ramp
  double didt_A_per_s = 0;           // gmaw-metrics on the log (NaN: none)
  // (didt - target) / |target|: in the arc a positive error is a slower
  // fall (-17.6 A/ms against -20 gives +0.12); NaN for a target of 0.
  double didt_error = 0;
  double true_didt_A_per_s = 0;      // the same on the true current
  double true_didt_error = 0;
  std::size_t settled = 0;           // phases whose ramp settled
  double settling_time_mean_s = 0;   // over the settled ones (NaN: none)
  double settling_time_max_s = 0;
  double mean_response_settling_time_s = 0;  // of the mean response (NaN: never)
  // Detection of this phase's onsets.
  std::size_t detected = 0;
  std::size_t missed = 0;
  std::size_t late = 0;
  double detection_delay_mean_s = 0;  // over the detected ones (NaN: none)
  double detection_delay_p95_s = 0;  // the 95th percentile
  double detection_delay_max_s = 0;
  std::size_t false_detections = 0;  // entries into this phase, none true
  // Loop health. The spread over phases of each phase's ramp error,
  // (true slope - target) / |target| (its standard deviation; NaN under
  // two phases). The residual oscillation: the true current about its
  // least-squares line over the second half of each ramp, pooled: its rms
  // and its frequency from the sign changes (NaN: no ramp of 16 samples).
  double ramp_error_sd = 0;
  double oscillation_rms_A = 0;
  double oscillation_frequency_Hz = 0;
};

struct ClosedLoopResults {
  std::uint64_t control_steps = 0;
  std::size_t cycles = 0;                 // gmaw-metrics' count on the log
  ClosedLoopPhaseResult short_circuit;
  ClosedLoopPhaseResult arc;
  double time_at_e_w_min_s = 0;
  double time_at_e_w_max_s = 0;
  double fraction_at_limits = 0;          // of the controller's steps
  double peak_current_A = 0;              // of the true current
  std::size_t current_saturated = 0;      // controller ADC samples clamped
  std::size_t voltage_saturated = 0;
  WeldMetrics metrics;                    // of the log

  const ClosedLoopPhaseResult& phase(Phase p) const {
    return p == Phase::kShortCircuit ? short_circuit : arc;
  }
};

struct ClosedLoopSimulation {
  WeldLog log;
  std::vector<SwitchingInstant> switches;  // the truth, after t = 0
  ClosedLoopResults results;
};

// The log rate a run at `control_rate_Hz` logs at when `wanted_log_rate_Hz`
// is asked for: the control rate divided by the whole number
// max(1, floor(control_rate_Hz / wanted_log_rate_Hz)), so that it divides
// the control rate and is at least the rate wanted (or the control rate
// itself, when that is lower): 50 kHz at 100 and 200 kHz, 45 kHz at 45 kHz,
// 60 kHz at 120 kHz. The design's runs log at this rate, so that any
// control rate can be verified.
double ClosedLoopLogRate_Hz(double control_rate_Hz, double wanted_log_rate_Hz);

// Simulates `options.duration_s` of welding `model` under the controller
// table `controller` (which must satisfy ControllerConfigIsValid). Throws
// std::invalid_argument on invalid options, table or model, or a log rate
// that does not divide the control rate.
ClosedLoopSimulation SimulateClosedLoop(const CircuitModel& model,
                                        const ControllerConfig& controller,
                                        const ClosedLoopOptions& options);
// The same into `result`, reusing its storage (a Monte Carlo allocates its
// samples once).
void SimulateClosedLoop(const CircuitModel& model,
                        const ControllerConfig& controller,
                        const ClosedLoopOptions& options,
                        ClosedLoopSimulation* result);

// The same loop around any plant (weld_plant.h), e.g. the physical
// process (physical_process.h): the plant starts at t = 0 in the arc at
// options.initial_current_A; options.transfer and plant_substeps' role
// for the transfer are the plant's business (each substep is one Advance).
//
// `observer`, when given, is called around every control step: before it
// (where the firmware's main loop may hand the controller new gains,
// SwitchedCurrentController::SetGains, as a gain schedule does) and after
// it with the command.
class ControlStepObserver {
 public:
  virtual ~ControlStepObserver() = default;
  // Before step k, at t_k = k / control_rate_Hz, with the samples the
  // step is about to take (i_k, u_k as the ADC gives them).
  virtual void BeforeStep(std::size_t k, double t_s, float i_sample_A, float u_sample_V,
                          controller::SwitchedCurrentController& controller) = 0;
  // After step k: E_W,cmd,k (before the computation delay).
  virtual void AfterStep(std::size_t k, double t_s, float e_w_command_V,
                         const controller::SwitchedCurrentController& controller) = 0;
};
void SimulateClosedLoop(WeldPlant& plant, const ControllerConfig& controller,
                        const ClosedLoopOptions& options, ClosedLoopSimulation* result,
                        ControlStepObserver* observer = nullptr);

// The results as design.json records them ($.closed_loop.results): units
// in the keys, NaN as null.
nlohmann::ordered_json ClosedLoopResultsToJson(const ClosedLoopResults& results);

// The closed-loop record ("schema": "gmaw-closed-loop/1"): the model, the
// controller table, the options, the results and every switching instant.
nlohmann::ordered_json ClosedLoopRecordToJson(const CircuitModel& model,
                                              const ControllerConfig& controller,
                                              const ClosedLoopOptions& options,
                                              const ClosedLoopSimulation& simulation);

// What gmaw-sim --design does: reads the model (gmaw-model/1) and the
// controller table from design.json's $.controller, simulates, writes the
// log to `log_path` and, unless `record_path` is empty, the record there;
// both formatted first, each written atomically; the log's metadata
// carries the sha256 of the model and the design. Throws InputError for an
// unreadable input (with its JSON path) or an unwritable output.
ClosedLoopSimulation SimulateClosedLoopToFiles(const std::string& model_path,
                                               const std::string& design_path,
                                               const ClosedLoopOptions& options,
                                               const std::string& log_path,
                                               const std::string& record_path);

// gmaw-sim --process physical --design D.json: the same with the physical
// process of `physical_path` (gmaw-physical/1; the defaults when empty) as
// the plant, its rupture thresholds drawn from StreamSeed(seed, 1). The
// record is the closed-loop record with "process" (the parameters) in
// place of "model"; the log's metadata carries "process": "physical" and
// the sha256 of the parameter file and the design.
ClosedLoopSimulation SimulatePhysicalClosedLoopToFiles(const std::string& physical_path,
                                                       const std::string& design_path,
                                                       const ClosedLoopOptions& options,
                                                       const std::string& log_path,
                                                       const std::string& record_path);

}  // namespace gmaw
