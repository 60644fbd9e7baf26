// The physical process (physical_process.h): each effect's physics on its
// own, the parameter file, the open-loop log as gmaw-metrics reads it, and
// determinism.

#include "gmaw/sim/physical_process.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gmaw/core/errors.h"
#include "gmaw/log/weld_log.h"
#include "gmaw/log/weld_metrics.h"

namespace gmaw {
namespace {

constexpr double kStep_s = 0.5e-6;  // the default integration step

// Every effect off: the circuit with a constant-length arc, ideal sensors
// and source. A test turns on the one it looks at.
PhysicalProcessParameters AllOff() {
  PhysicalProcessParameters p;
  PhysicalEffects& e = p.effects;
  e = {false, false, false, false, false, false, false, false, false, false, false, false};
  return p;
}

// Advances `plant` to `t_end_s` in steps of `step_s` at E_W = e_w_V.
void AdvanceTo(PhysicalWeldPlant& plant, double e_w_V, double t_end_s, double step_s,
         std::vector<SwitchingInstant>* switches) {
  const auto steps = static_cast<long>(std::llround((t_end_s - plant.time_s()) / step_s));
  const double t0 = plant.time_s();
  for (long k = 1; k <= steps; ++k) plant.Advance(e_w_V, t0 + k * step_s, switches);
}

double MeltingRate(const PhysicalProcessParameters& p, double i, double stickout) {
  return p.melting_alpha_m_per_A_s * i + p.melting_beta_per_A2_s * stickout * i * i;
}

TEST(PhysicalProcess, ArcLengthSettlesWhereMeltingBalancesTheFeed) {
  PhysicalProcessParameters p = AllOff();
  p.effects.arc_length_dynamics = true;
  p.effects.arc_voltage_length = true;
  p.effects.stickout_resistance = true;
  // No droplet: the arc self-regulates without short circuits.
  PhysicalWeldPlant plant(p, 1, 200);
  std::vector<SwitchingInstant> switches;
  AdvanceTo(plant, 27.0, 0.4, 20e-6, &switches);
  ASSERT_TRUE(switches.empty());
  const double i = plant.current_A();
  // The self-regulation's time constant is some ms: after 0.4 s the
  // balance holds to well under 0.1 % of the feed.
  constexpr double kBalanceTolerance = 1e-3;
  EXPECT_NEAR(MeltingRate(p, i, plant.stickout_m()) / p.wire_feed_m_per_s, 1.0,
              kBalanceTolerance);
  EXPECT_GT(plant.arc_length_m(), 0);
  EXPECT_LT(plant.arc_length_m(), p.ctwd_m);
}

TEST(PhysicalProcess, ArcVoltageTracksTheArcLengthWithinAnArc) {
  PhysicalProcessParameters p = AllOff();
  p.effects.arc_length_dynamics = true;
  p.effects.arc_voltage_length = true;
  p.effects.stickout_resistance = true;
  PhysicalWeldPlant plant(p, 1, 250);
  std::vector<SwitchingInstant> switches;
  for (int k = 1; k <= 40; ++k) {
    plant.Advance(30.0, k * 1e-3, &switches);
    const double l = plant.arc_length_m();
    const double i = plant.current_A();
    const double expected = p.arc_U0_V + p.arc_R_col_ohm * i + p.arc_field_V_per_m * l +
                            p.stickout_resistivity_ohm_per_m * (p.ctwd_m - l) * i;
    EXPECT_NEAR(plant.joint_voltage_V(), expected, 1e-9) << "at " << k << " ms";
  }
  // And the arc did move: the voltage moved with it.
  EXPECT_GT(std::abs(plant.arc_length_m() - p.reignition_length_m), 0.5e-3);
}

TEST(PhysicalProcess, WithTheArcVoltageLengthOffTheVoltageIgnoresTheLength) {
  PhysicalProcessParameters p = AllOff();
  p.effects.arc_length_dynamics = true;
  PhysicalWeldPlant plant(p, 1, 250);
  std::vector<SwitchingInstant> switches;
  AdvanceTo(plant, 30.0, 20e-3, 20e-6, &switches);
  const double i = plant.current_A();
  EXPECT_NEAR(plant.joint_voltage_V(),
              p.arc_U0_V + p.arc_R_col_ohm * i + p.arc_field_V_per_m * p.reignition_length_m,
              1e-9);
}

TEST(PhysicalProcess, TheDropletTouchesThePoolWhenItsDiameterReachesTheArcLength) {
  PhysicalProcessParameters p = AllOff();
  p.effects.arc_length_dynamics = true;
  p.effects.droplet = true;
  PhysicalWeldPlant plant(p, 1, 200);
  std::vector<SwitchingInstant> switches;
  double gap_before = 1;
  while (switches.empty() && plant.time_s() < 0.1) {
    gap_before = plant.arc_length_m() - plant.droplet_diameter_m();
    plant.Advance(22.0, plant.time_s() + kStep_s, &switches);
  }
  ASSERT_EQ(switches.size(), 1u);
  EXPECT_EQ(switches[0].phase, Phase::kShortCircuit);
  // The gap closes at most a few um per step: contact within one step.
  EXPECT_GT(gap_before, 0);
  EXPECT_LT(gap_before, 1e-6);
  EXPECT_EQ(plant.phase(), Phase::kShortCircuit);
}

TEST(PhysicalProcess, TheBridgeRupturesWhenThePinchImpulseReachesItsThreshold) {
  PhysicalProcessParameters p = AllOff();
  p.effects.droplet = true;
  p.effects.arc_length_dynamics = true;
  p.effects.neck = true;
  PhysicalWeldPlant plant(p, 1, 200);
  std::vector<SwitchingInstant> switches;
  // To the first short circuit, then through it, integrating i^2 dt by
  // the trapezoid rule at the integration step.
  while (switches.empty()) plant.Advance(22.0, plant.time_s() + kStep_s, &switches);
  const double onset_s = switches[0].t_s;
  double impulse = 0;
  double previous_i = plant.current_A();
  while (switches.size() == 1 && plant.time_s() < 0.1) {
    plant.Advance(22.0, plant.time_s() + kStep_s, &switches);
    const double i = plant.current_A();
    impulse += 0.5 * (previous_i * previous_i + i * i) * kStep_s;
    previous_i = i;
  }
  ASSERT_EQ(switches.size(), 2u);
  EXPECT_EQ(switches[1].phase, Phase::kArc);
  // The threshold is the law's mean with the random rupture off; the
  // trapezoid over the whole last step overshoots by at most i^2 h
  // (300^2 A^2 x 0.5 us = 0.045 A^2 s).
  constexpr double kImpulseTolerance_A2_s = 0.1;
  EXPECT_NEAR(impulse, p.pinch_threshold_A2_s.mean, kImpulseTolerance_A2_s);
  EXPECT_GT(switches[1].t_s - onset_s, 0.5e-3);
  // Re-ignition at the short initial arc length.
  EXPECT_NEAR(plant.arc_length_m(), p.reignition_length_m, 1e-6);
}

TEST(PhysicalProcess, TheNecksResistanceRisesTowardsRupture) {
  PhysicalProcessParameters p = AllOff();
  p.effects.droplet = true;
  p.effects.arc_length_dynamics = true;
  p.effects.neck = true;
  PhysicalWeldPlant plant(p, 1, 200);
  std::vector<SwitchingInstant> switches;
  while (switches.empty()) plant.Advance(22.0, plant.time_s() + kStep_s, &switches);
  const double first = plant.joint_voltage_V() / plant.current_A();
  EXPECT_NEAR(first, p.bridge_R_ohm, 1e-4);
  double last = first;
  while (switches.size() == 1) {
    last = plant.joint_voltage_V() / plant.current_A();
    plant.Advance(22.0, plant.time_s() + kStep_s, &switches);
  }
  // x -> 1 at rupture: R_b -> m R_b0, to within the last step.
  EXPECT_NEAR(last / p.bridge_R_ohm, p.neck_rupture_ratio, 0.01);
}

TEST(PhysicalProcess, TheCurrentSensorsLagIsTheFirstOrderStep) {
  // With the sensor lag on and everything else off, an arc whose current
  // steps (the inverter ideal: E_W stepped) is seen through 1/(1 + tau s).
  PhysicalProcessParameters p = AllOff();
  p.effects.current_sensor_lag = true;
  p.current_sensor_time_constant_s = 50e-6;  // long against the current's rise
  p.L_H = 1e-6;  // and the circuit fast: L/R = 21 us with these resistances
  p.cable_L_H = 0;
  PhysicalWeldPlant plant(p, 1, 100);
  std::vector<SwitchingInstant> switches;
  AdvanceTo(plant, plant.SteadyArcSourceVoltage_V(100), 200e-6, kStep_s, &switches);
  const double target = 300;
  const double e_w = plant.SteadyArcSourceVoltage_V(target);
  const double t0 = plant.time_s();
  for (int k = 1; k <= 2000; ++k) {
    plant.Advance(e_w, t0 + k * kStep_s, &switches);
  }
  // After 1 ms = 20 tau both have settled...
  EXPECT_NEAR(plant.sensed_current_A(), target, 0.01);
  // ... and in between the sensor lags: the first-order response to the
  // circuit's own first-order rise, y = x_final (1 - (tau1 e^-t/tau1 -
  // tau2 e^-t/tau2) / (tau1 - tau2)), checked at t = 40 us.
  PhysicalWeldPlant again(p, 1, 100);
  AdvanceTo(again, plant.SteadyArcSourceVoltage_V(100), 200e-6, kStep_s, &switches);
  for (int k = 1; k <= 80; ++k) again.Advance(e_w, t0 + k * kStep_s, &switches);
  const double R = p.RL_ohm + p.cable_R_ohm + p.arc_R_col_ohm;
  const double tau_circuit = p.L_H / R;
  const double tau_sensor = p.current_sensor_time_constant_s;
  const double t = 40e-6;
  const double shape =
      1 - (tau_sensor * std::exp(-t / tau_sensor) - tau_circuit * std::exp(-t / tau_circuit)) /
              (tau_sensor - tau_circuit);
  EXPECT_NEAR(again.sensed_current_A(), 100 + (target - 100) * shape, 0.05);
  EXPECT_NEAR(again.current_A(), target - (target - 100) * std::exp(-t / tau_circuit), 0.05);
}

TEST(PhysicalProcess, GainErrorAndSkewShiftWhatTheSensorsReport) {
  PhysicalProcessParameters p = AllOff();
  p.effects.gain_error = true;
  PhysicalWeldPlant plant(p, 1, 200);
  std::vector<SwitchingInstant> switches;
  AdvanceTo(plant, plant.SteadyArcSourceVoltage_V(200), 100e-6, kStep_s, &switches);
  EXPECT_NEAR(plant.sensed_current_A(), (1 + p.current_gain_error) * plant.current_A(), 1e-9);
  EXPECT_NEAR(plant.sensed_voltage_V(), (1 + p.voltage_gain_error) * plant.joint_voltage_V(),
              1e-9);

  // The skew: the current converted t_skew before the voltage, on a
  // current that falls (E_W below the arc's steady voltage).
  PhysicalProcessParameters skewed = AllOff();
  skewed.effects.channel_skew = true;
  skewed.channel_skew_s = 2e-6;
  PhysicalWeldPlant a(skewed, 1, 200);
  PhysicalWeldPlant b(AllOff(), 1, 200);
  AdvanceTo(a, 10.0, 100e-6, kStep_s, &switches);
  AdvanceTo(b, 10.0, 98e-6, kStep_s, &switches);
  EXPECT_NEAR(a.sensed_current_A(), b.current_A(), 1e-9);
  EXPECT_NEAR(a.sensed_voltage_V(), a.joint_voltage_V(), 1e-12);
}

TEST(PhysicalProcess, AtTheTerminalsTheVoltageAddsTheCablesDrop) {
  PhysicalProcessParameters p = AllOff();
  p.voltage_at = VoltageSensing::kTerminals;
  PhysicalWeldPlant plant(p, 1, 200);
  std::vector<SwitchingInstant> switches;
  const double e_w = 25.0;
  AdvanceTo(plant, e_w, 100e-6, kStep_s, &switches);
  const double i = plant.current_A();
  const double u = plant.joint_voltage_V();
  const double didt = (e_w - (p.RL_ohm + p.cable_R_ohm) * i - u) / (p.L_H + p.cable_L_H);
  EXPECT_NEAR(plant.sensed_voltage_V(), u + p.cable_R_ohm * i + p.cable_L_H * didt, 1e-9);
  EXPECT_GT(plant.sensed_voltage_V() - u, 1.0);  // 10 mOhm x 200 A, and L_c di/dt
}

TEST(PhysicalProcess, TheInvertersOutputFollowsTheCommandAfterItsDelayAndLag) {
  PhysicalProcessParameters p = AllOff();
  p.effects.inverter_lag = true;
  p.effects.pwm_delay = true;
  PhysicalWeldPlant plant(p, 1, 200);
  std::vector<SwitchingInstant> switches;
  const double start = plant.inverter_output_V();
  AdvanceTo(plant, start + 10, p.pwm_delay_s, kStep_s, &switches);
  EXPECT_NEAR(plant.inverter_output_V(), start, 1e-12) << "nothing before t_pwm";
  AdvanceTo(plant, start + 10, p.pwm_delay_s + p.inverter_time_constant_s, kStep_s, &switches);
  // One tau after the delay: 1 - e^-1 of the step, RK4 at h = tau / 40.
  EXPECT_NEAR(plant.inverter_output_V() - start, 10 * (1 - std::exp(-1.0)), 1e-6);
}

TEST(PhysicalProcess, EachEffectChangesTheLogWhenTurnedOffAlone) {
  ProcessSimulationOptions options;
  options.duration_s = 0.03;
  options.excitation.e_w_V = 22;
  options.acquisition.adc_bits = 0;
  options.acquisition.current_noise_sd_A = 0;
  options.acquisition.voltage_noise_sd_V = 0;
  // A PRBS around 22 V: a constant E_W would hide the PWM delay.
  options.excitation.kind = ExcitationKind::kPrbs;
  options.excitation.amplitude_V = 2;
  const PhysicalProcessParameters defaults;
  const std::string reference = FormatWeldLog(SimulatePhysicalProcess(defaults, options).log);
  const auto flags = [](PhysicalEffects& e) {
    return std::vector<std::pair<const char*, bool*>>{
        {"arc_length_dynamics", &e.arc_length_dynamics},
        {"arc_voltage_length", &e.arc_voltage_length},
        {"stickout_resistance", &e.stickout_resistance},
        {"neck", &e.neck},
        {"droplet", &e.droplet},
        {"random_rupture", &e.random_rupture},
        {"inverter_lag", &e.inverter_lag},
        {"pwm_delay", &e.pwm_delay},
        {"current_sensor_lag", &e.current_sensor_lag},
        {"voltage_sensor_lag", &e.voltage_sensor_lag},
        {"gain_error", &e.gain_error},
        {"channel_skew", &e.channel_skew}};
  };
  PhysicalProcessParameters probe;
  const std::size_t count = flags(probe.effects).size();
  for (std::size_t k = 0; k < count; ++k) {
    PhysicalProcessParameters off;
    const auto [name, flag] = flags(off.effects)[k];
    *flag = false;
    EXPECT_TRUE(FormatWeldLog(SimulatePhysicalProcess(off, options).log) != reference) << name;
  }
}

TEST(PhysicalProcess, TheAdcQuantisesToItsStep) {
  ProcessSimulationOptions options;
  options.duration_s = 0.02;
  options.excitation.e_w_V = 22;
  const PhysicalSimulation run = SimulatePhysicalProcess(PhysicalProcessParameters{}, options);
  const double current_lsb = 2 * options.acquisition.current_full_scale_A / 4096;
  const double voltage_lsb = 2 * options.acquisition.voltage_full_scale_V / 4096;
  for (std::size_t k = 0; k < run.log.size(); ++k) {
    ASSERT_EQ(std::fmod(run.log.i_w_A[k], current_lsb), 0.0) << k;
    ASSERT_EQ(std::fmod(run.log.u_arc_V[k], voltage_lsb), 0.0) << k;
  }
}

TEST(PhysicalProcess, TheOpenLoopLogHasThePlausibleShortCircuitTransferOfTheDefaults) {
  ProcessSimulationOptions options;
  options.duration_s = 0.3;
  options.excitation.e_w_V = 21.1;
  const PhysicalSimulation run = SimulatePhysicalProcess(PhysicalProcessParameters{}, options);
  const WeldLog log = ParseWeldLog(FormatWeldLog(run.log), "physical.csv");
  const WeldMetrics metrics = ComputeWeldMetrics(log);
  // Short-circuit transfer of 1.2 mm wire at about 200 A: tens to about a
  // hundred short circuits a second, each of a few ms (the paper's table
  // 9: 2.5 ms short circuits, 8.7 ms arcs).
  EXPECT_GE(metrics.sc_rate_per_s, 30);
  EXPECT_LE(metrics.sc_rate_per_s, 150);
  EXPECT_GE(metrics.t_sc_mean_ms, 1);
  EXPECT_LE(metrics.t_sc_mean_ms, 6);
  EXPECT_GE(metrics.t_arc_mean_ms, 3);
  EXPECT_LE(metrics.t_arc_mean_ms, 20);
  EXPECT_GT(metrics.i_rms_A, 100);
  EXPECT_LT(metrics.i_rms_A, 400);
  EXPECT_EQ(run.current_saturated, 0u);
}

TEST(PhysicalProcess, TheSameSeedGivesTheSameLogBytesAndAnotherSeedAnotherLog) {
  ProcessSimulationOptions options;
  options.duration_s = 0.05;
  options.excitation.e_w_V = 21.1;
  const PhysicalProcessParameters p;
  const std::string first = FormatWeldLog(SimulatePhysicalProcess(p, options).log);
  EXPECT_EQ(FormatWeldLog(SimulatePhysicalProcess(p, options).log), first);
  options.seed = 2;
  EXPECT_NE(FormatWeldLog(SimulatePhysicalProcess(p, options).log), first);
}

TEST(PhysicalProcessFile, ReadsEveryKeyAndKeepsTheDefaultsOfTheOthers) {
  const JsonDocument document = JsonDocument::Parse(
      R"({"schema": "gmaw-physical/1", "wire": {"feed_m_per_s": 0.1},
          "sensors": {"voltage_at": "terminals"}, "effects": {"neck": false}})",
      "P.json");
  const PhysicalProcessParameters p = PhysicalProcessFromJson(document.root());
  EXPECT_EQ(p.wire_feed_m_per_s, 0.1);
  EXPECT_EQ(p.voltage_at, VoltageSensing::kTerminals);
  EXPECT_FALSE(p.effects.neck);
  EXPECT_TRUE(p.effects.droplet);
  EXPECT_EQ(p.ctwd_m, PhysicalProcessParameters{}.ctwd_m);
}

TEST(PhysicalProcessFile, WritesWhatItReads) {
  const PhysicalProcessParameters defaults;
  const nlohmann::ordered_json json = PhysicalProcessToJson(defaults);
  const JsonDocument document = JsonDocument::Parse(json.dump(), "P.json");
  EXPECT_EQ(PhysicalProcessToJson(PhysicalProcessFromJson(document.root())), json);
}

TEST(PhysicalProcessFile, RefusesAValueOutsideItsRangeWithThePathAndTheRange) {
  const JsonDocument document = JsonDocument::Parse(
      R"({"schema": "gmaw-physical/1", "wire": {"ctwd_m": 0.5}})", "P.json");
  try {
    PhysicalProcessFromJson(document.root());
    FAIL() << "accepted a 0.5 m stickout";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("P.json"), std::string::npos) << message;
    EXPECT_NE(message.find("$.wire.ctwd_m"), std::string::npos) << message;
    EXPECT_NE(message.find("[0.005, 0.04]"), std::string::npos) << message;
  }
}

TEST(PhysicalProcessFile, RefusesAnUnknownKey) {
  const JsonDocument document = JsonDocument::Parse(
      R"({"schema": "gmaw-physical/1", "arc": {"U_0_V": 15}})", "P.json");
  EXPECT_THROW(PhysicalProcessFromJson(document.root()), InputError);
}

}  // namespace
}  // namespace gmaw
