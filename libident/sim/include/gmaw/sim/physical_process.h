#pragma once
// The short-circuit GMAW process as welding physics describes it, rather
// than as the switched circuit that gmaw-ident fits (circuit_model.h): the
// plant behind `gmaw-sim --process physical`, open loop and closed loop.
//
// The circuit, from the inverter's output e to the arc or the bridge:
//
//   (L + L_c) di/dt = e - (R_L + R_c) i - u_j          i >= 0 (the output
//                                                      diode: no reverse current)
//   u_j = U_0 + R_col i + E_a l + rho s i               arc (u_j: contact tip to work)
//   u_j = R_b(x) i + rho s i                            short circuit
//   s   = CTWD - l                                      the stickout
//
// The arc length l (electrode tip to pool) and the droplet volume V on the
// tip, in the arc:
//
//   dl/dt = v_melt - v_wire,   v_melt = alpha i + beta s i^2
//   dV/dt = A_w v_melt,        A_w = pi d_w^2 / 4,  d_drop = (6 V / pi)^(1/3)
//
// A short circuit begins when the droplet touches the pool, l - d_drop = 0
// (with the droplet off: when l = 0). In it l = 0, and the pinch impulse
//
//   P = integral_{t_sc} i^2 dt
//
// narrows the bridge's neck, whose resistance rises towards rupture,
// R_b(x) = R_b0 (1 + (m - 1) x^2), x = P / P* in [0, 1], m the ratio of
// the neck's resistance at rupture to the bridge's at contact; the bridge
// ruptures when P reaches P*, drawn per droplet (log-normal), and the arc
// re-ignites at the short length l_0 with the droplet's residual volume V_0.
//
// Between the controller and the weld:
//   - the inverter's output follows the command after a delay of one PWM
//     period, t_pwm, and through a first-order lag tau_inv:
//       tau_inv de/dt = E_W(t - t_pwm) - e;
//   - each sensor is a first-order low-pass (tau_I, tau_U) with a gain
//     error (g_I, g_U): y = (1 + g) x / (1 + tau s);
//   - the voltage is measured at the torch (u_j) or at the machine's
//     terminals (u_j + R_c i + L_c di/dt);
//   - the two channels are converted t_skew apart: the current t_skew before
//     the voltage (t_skew < 0: after);
//   - the ADC's noise and quantisation are the acquisition's (acquisition.h).
//
// Integration: a fixed step h (default 0.5 us, 40 steps per 50 kHz log
// sample, 20 per 100 kHz control period), classical fourth-order
// Runge-Kutta on (i, l, V, e, P), with E_W(t - t_pwm) taken at the step's
// start (so t_pwm acts in whole steps). The sensors' low-passes are exact
// for an input linear over the step (first-order hold). A phase end inside
// a step is placed by the secant of its event function (l - d_drop,
// P - P*) and the step redone to it; the rest of the step is done in the
// new phase. h is small against every time constant of the defaults (the
// shortest, tau_I = 3 us, is six steps), so RK4's error per log sample is
// far below the ADC's 0.5 A.
//
// Defaults, for 1.2 mm mild steel wire under Ar/CO2 at about 200 A, and
// where each comes from:
//   - source: L = 180 uH, R_L = 16 mOhm, the paper's machine
//     (data/model-paper.json, "known").
//   - cable: R_c = 10 mOhm, L_c = 5 uH: 2 x 5 m of 50 mm^2 copper (0.35
//     mOhm/m each way plus the clamps) and about 0.5 uH/m for the loop
//     (Lancaster, "The Physics of Welding", ch. on power sources).
//   - wire: d_w = 1.2 mm; v_wire = 0.09 m/s (5.4 m/min, the paper's table
//     9); CTWD = 15 mm, the usual short-arc setting.
//   - melting: alpha = 2.885e-4 m/(A s), beta = 5.22e-5 1/(A^2 s) in
//     Lesnewich's form (Lesnewich 1958, "Control of melting rate and metal
//     transfer in gas-shielded metal-arc welding"); the order of the values
//     fitted for 1.2 mm steel in the GMAW models that use it (e.g. Moore,
//     Naidu and Ozcelik 1997). Melting balances the feed near 210 A.
//   - arc: U_0 = 15.7 V, R_col = 22 mOhm, E_a = 636 V/m: the anode and
//     cathode falls, the column's resistance and field of Ar/CO2 arcs of a
//     few mm (Waszink and van den Heuvel 1982; Kim and Eagar; Joensson,
//     Murphy and Szekely 1995 give fields of 0.5 to 1 V/mm); l_0 = the
//     arc just after re-ignition, 1.2 mm (Planckaert et al. 2010, high-speed films).
//   - stickout: rho = 0.28 Ohm/m, the hot steel wire's resistance per length
//     averaged along the stickout (the same models' value; Lancaster).
//   - droplet: V_0 = 0, the whole droplet goes to the pool with the bridge.
//   - bridge: R_b0 = 4 mOhm, m = 5 (a few volts of rise before rupture, as
//     the voltage records of short-circuit transfer show: Planckaert et al.
//     2010; Lancaster); P* log-normal, mean 150 A^2 s, sd 50 A^2 s: the
//     pinch impulse of a short circuit of 2 to 3 ms at 200 to 300 A, the
//     order of the coupled transfer's calibrated law (metal_transfer.h).
//   - inverter: t_pwm = 10 us (one period at 100 kHz), tau_inv = 20 us (the
//     output filter and the transformer's leakage of an inverter source).
//   - sensors: tau_I = 3 us (a Hall-effect transducer of 50 kHz
//     bandwidth), tau_U = 5 us (an isolated voltage channel with its
//     anti-alias filter, 30 kHz), gain errors g_I = +1 %, g_U = -0.5 %
//     (the class of such transducers), t_skew = 1 us (two conversions of
//     one ADC in sequence), voltage at the torch.
// Each effect can be turned off alone (PhysicalEffects): then l is held at
// l_0, u_j has E_a l_0, rho = 0, R_b stays R_b0, contact is at l = 0,
// e = E_W, and so on, as each flag says.

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gmaw/core/json_file.h"
#include "gmaw/core/random.h"
#include "gmaw/log/weld_log.h"
#include "gmaw/sim/acquisition.h"
#include "gmaw/sim/metal_transfer.h"
#include "gmaw/sim/process_simulator.h"
#include "gmaw/sim/weld_plant.h"

namespace gmaw {

enum class VoltageSensing { kTorch, kTerminals };

// Each effect on (true) or off (false) alone.
struct PhysicalEffects {
  bool arc_length_dynamics = true;   // off: l held at l_0
  bool arc_voltage_length = true;    // off: E_a l_0 instead of E_a l
  bool stickout_resistance = true;   // off: rho = 0
  bool neck = true;                  // off: R_b = R_b0 throughout
  bool droplet = true;               // off: contact at l = 0
  bool random_rupture = true;        // off: P* = its mean
  bool inverter_lag = true;          // off: tau_inv = 0
  bool pwm_delay = true;             // off: t_pwm = 0
  bool current_sensor_lag = true;    // off: tau_I = 0
  bool voltage_sensor_lag = true;    // off: tau_U = 0
  bool gain_error = true;            // off: g_I = g_U = 0
  bool channel_skew = true;          // off: t_skew = 0
};

struct PhysicalProcessParameters {
  double L_H = 1.8e-4;                      // the source's L
  double RL_ohm = 0.016;                    // and R_L
  double cable_R_ohm = 0.010;               // R_c
  double cable_L_H = 5e-6;                  // L_c
  double wire_diameter_m = 1.2e-3;          // d_w
  double wire_feed_m_per_s = 0.09;          // v_wire
  double ctwd_m = 15e-3;                    // contact tip to work
  double melting_alpha_m_per_A_s = 2.885e-4;
  double melting_beta_per_A2_s = 5.22e-5;
  double arc_U0_V = 15.7;
  double arc_R_col_ohm = 0.022;
  double arc_field_V_per_m = 636;           // E_a
  double reignition_length_m = 1.2e-3;      // l_0
  double stickout_resistivity_ohm_per_m = 0.28;  // rho
  double residual_droplet_m3 = 0;           // V_0
  double bridge_R_ohm = 4e-3;               // R_b0
  double neck_rupture_ratio = 5;            // m
  LogNormalLaw pinch_threshold_A2_s{150.0, 50.0};  // P*
  double inverter_time_constant_s = 20e-6;  // tau_inv
  double pwm_delay_s = 10e-6;               // t_pwm
  double current_sensor_time_constant_s = 3e-6;  // tau_I
  double voltage_sensor_time_constant_s = 5e-6;  // tau_U
  double current_gain_error = 0.01;         // g_I
  double voltage_gain_error = -0.005;       // g_U
  double channel_skew_s = 1e-6;             // t_skew
  VoltageSensing voltage_at = VoltageSensing::kTorch;
  double step_s = 0.5e-6;                   // h
  PhysicalEffects effects;

  // Throws std::invalid_argument naming the value unless every value is
  // finite and in its physical range (positive where a size, >= 0 where
  // it may be off, |g| < 0.5, l_0 < CTWD, h <= 10 us).
  void Validate() const;
};

// Reads a gmaw-physical/1 file (docs/INTERFACES.md): every key optional,
// the defaults above. Throws InputError with the file and JSON path of a
// value out of its range (naming the range) or an unknown key.
PhysicalProcessParameters ReadPhysicalProcess(const std::string& path);
PhysicalProcessParameters PhysicalProcessFromJson(const JsonNode& root);
// The file's form, every value written.
nlohmann::ordered_json PhysicalProcessToJson(const PhysicalProcessParameters& p);

// The plant. Starts at t = 0 at a re-ignition: in the arc, l = l_0, V =
// V_0, i = initial_current_A, e = E_W = the arc's steady voltage there,
// sensors settled.
class PhysicalWeldPlant final : public WeldPlant {
 public:
  PhysicalWeldPlant(const PhysicalProcessParameters& parameters, std::uint64_t seed,
                    double initial_current_A);

  double current_A() const override { return x_.i; }
  double joint_voltage_V() const override;
  double sensed_current_A() const override;
  double sensed_voltage_V() const override;
  Phase phase() const override { return phase_; }
  double peak_current_A() const override { return peak_A_; }
  void Advance(double e_w_V, double t_end_s,
               std::vector<SwitchingInstant>* switches) override;
  double SteadyArcSourceVoltage_V(double current_A) const override;

  // The state, for tests.
  double arc_length_m() const { return x_.l; }
  double droplet_volume_m3() const { return x_.v; }
  double droplet_diameter_m() const;
  double inverter_output_V() const { return x_.e; }
  double pinch_impulse_A2_s() const { return x_.p; }
  double pinch_threshold_A2_s() const { return threshold_A2_s_; }
  double stickout_m() const;
  double time_s() const { return t_s_; }
  // The voltage at the point the sensor measures, before the sensor.
  double measured_point_voltage_V() const;

 private:
  struct State {
    double i = 0, l = 0, v = 0, e = 0, p = 0;
  };
  // The effective parameters (the effects applied).
  struct Effective {
    double tau_inv = 0, t_pwm = 0, tau_I = 0, tau_U = 0, g_I = 0, g_U = 0, skew = 0;
    double rho = 0, E_a = 0;
  };

  State Derivative(const State& x, double command_V) const;
  double JointVoltage(const State& x) const;
  double PointVoltage(const State& x, double command_V) const;
  State RungeKutta(const State& x, double command_V, double h) const;
  double Event(const State& x) const;  // the phase ends where it reaches 0
  void Step(double h, double command_V, std::vector<SwitchingInstant>* switches);
  void SwitchPhase(std::vector<SwitchingInstant>* switches);
  double DelayedCommand_V(double t_s) const;

  PhysicalProcessParameters p_;
  Effective eff_;
  Random random_;
  double wire_area_m2_;
  State x_;
  Phase phase_ = Phase::kArc;
  double t_s_ = 0;
  double threshold_A2_s_ = 0;
  double peak_A_ = 0;
  double last_command_V_ = 0;
  // Sensors' outputs and their recent history (for the skew).
  double sensor_i_ = 0, sensor_u_ = 0;
  std::deque<std::pair<double, double>> history_i_, history_u_;  // (t, y)
  std::deque<std::pair<double, double>> commands_;  // (t issued, E_W)
};

// gmaw-sim --process physical in open loop: the plant driven by E_W
// (constant or an excitation, held over each sample), its sensors sampled
// by the acquisition at its rate (noise, ADC: acquisition.h), the log in
// gmaw-sim's format. Starts at a re-ignition at the arc's steady current
// at E_0 and l_0. `options.transfer` does not apply (the transfer is the
// plant's). The plant draws P* from StreamSeed(seed, 1), the noise from
// (seed, 2), the excitation from (seed, 3), as the circuit's simulator.
struct PhysicalSimulation {
  WeldLog log;
  std::vector<SwitchingInstant> switches;  // the truth, after t = 0
  double initial_current_A = 0;
  double peak_current_A = 0;
  std::size_t current_saturated = 0;
  std::size_t voltage_saturated = 0;
};
PhysicalSimulation SimulatePhysicalProcess(const PhysicalProcessParameters& parameters,
                                           const ProcessSimulationOptions& options);

// The arc's steady current at E_W = e_w_V and l = l_0 (0 when E_W is below
// the arc's voltage at zero current).
double PhysicalSteadyArcCurrent_A(const PhysicalProcessParameters& parameters,
                                  double e_w_V);

// The truth of an open-loop run ("schema": "gmaw-physical-truth/1"): the
// parameters, seed, duration, initial current, peak, saturated samples,
// phase-duration statistics and every switch.
nlohmann::ordered_json PhysicalTruthToJson(const PhysicalProcessParameters& parameters,
                                           const ProcessSimulationOptions& options,
                                           const PhysicalSimulation& simulation);

// What gmaw-sim --process physical does in open loop: reads the parameters
// from `physical_path` (defaults when empty), simulates, writes the log
// (and the truth unless `truth_path` is empty), both formatted first, each
// atomically; the log's metadata names the process and carries the
// parameter file's sha256. Throws InputError for an unreadable input or an
// unwritable output.
PhysicalSimulation SimulatePhysicalProcessToFiles(const std::string& physical_path,
                                                  const ProcessSimulationOptions& options,
                                                  const std::string& log_path,
                                                  const std::string& truth_path);

}  // namespace gmaw
