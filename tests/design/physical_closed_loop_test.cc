// The firmware's controller core closed around the physical process
// (physical_process.h) through the same loop as around the circuit
// (closed_loop_simulation.h): the sample design runs, and the phase
// detector's voltage rule keeps re-ignition detection prompt when a fast
// short-circuit loop holds the current up through the re-ignition.

#include <string>

#include <gtest/gtest.h>

#include "gmaw/design/closed_loop_simulation.h"
#include "gmaw/design/control_spec.h"
#include "gmaw/design/controller_config.h"
#include "gmaw/design/pid_gains.h"
#include "gmaw/log/weld_log.h"
#include "gmaw/sim/physical_process.h"
#include "testing/data_dir.h"

namespace gmaw {
namespace {

using testing::kData;

// The INTERFACES.md "late" threshold of the closed loop is 50 us; the
// bound asked of re-ignition detection on the physical process is 100 us:
// the sensors' lag (3 and 5 us), one sample of the ADC, the N_U = 3
// samples of the voltage rule, and the margin of a noisy arc voltage.
constexpr double kReignitionDetectionBound_s = 100e-6;

class PhysicalClosedLoopTest : public ::testing::Test {
 protected:
  const ControlSpec spec_ = ReadControlSpec(kData + "spec-paper.json");
  const SwitchedPidGains paper_ = ReadGainsFile(kData + "gains-paper-5pct.json");

  static ClosedLoopOptions Options() {
    ClosedLoopOptions options;
    options.duration_s = 0.3;  // about 25 cycles
    options.seed = 3;
    return options;
  }
  static ClosedLoopSimulation Run(const ControllerConfig& table,
                                  const ClosedLoopOptions& options) {
    PhysicalWeldPlant plant(PhysicalProcessParameters{}, StreamSeed(options.seed, 1),
                            options.initial_current_A);
    ClosedLoopSimulation simulation;
    SimulateClosedLoop(plant, table, options, &simulation);
    return simulation;
  }
};

TEST_F(PhysicalClosedLoopTest, TheSampleDesignWeldsThePhysicalProcessWithEveryPhaseDetected) {
  const ClosedLoopSimulation run = Run(MakeControllerConfig(paper_, spec_), Options());
  const ClosedLoopResults& r = run.results;
  EXPECT_GE(r.short_circuit.phases, 10u);
  EXPECT_EQ(r.short_circuit.missed, 0u);
  EXPECT_EQ(r.arc.missed, 0u);
  EXPECT_EQ(r.short_circuit.false_detections, 0u);
  EXPECT_EQ(r.arc.false_detections, 0u);
  EXPECT_LT(r.peak_current_A, 600);
  EXPECT_GT(r.cycles, 5u);
}

TEST_F(PhysicalClosedLoopTest, AFastShortCircuitLoopNoLongerDelaysReIgnitionDetection) {
  // The short circuit's Kp doubled: at the re-ignition the loop keeps the
  // current near its ramp, and the gradient turns late or not at all.
  SwitchedPidGains fast = paper_;
  fast.short_circuit.Kp *= 2;
  ClosedLoopOptions options = Options();
  options.acquisition.current_noise_sd_A = 0;
  options.acquisition.voltage_noise_sd_V = 0;
  options.acquisition.adc_bits = 0;
  ControllerConfig table = MakeControllerConfig(fast, spec_);
  ASSERT_GT(table.detector.reignition_voltage_samples, 0u);
  const ClosedLoopPhaseResult with_rule = Run(table, options).results.arc;
  table.detector.reignition_voltage_samples = 0;  // the gradient rule alone
  const ClosedLoopPhaseResult gradient_only = Run(table, options).results.arc;

  ASSERT_GT(with_rule.detected, 10u);
  EXPECT_EQ(with_rule.missed, 0u);
  EXPECT_LE(with_rule.detection_delay_max_s, kReignitionDetectionBound_s);
  EXPECT_EQ(with_rule.late, 0u);
  // Without the voltage rule the same welds see late re-ignitions.
  EXPECT_GT(gradient_only.late, 0u);
  EXPECT_GT(gradient_only.detection_delay_max_s, with_rule.detection_delay_max_s);
}

TEST_F(PhysicalClosedLoopTest, TheSameSeedGivesTheSameLogBytes) {
  const ControllerConfig table = MakeControllerConfig(paper_, spec_);
  ClosedLoopOptions options = Options();
  options.duration_s = 0.05;
  const std::string first = FormatWeldLog(Run(table, options).log);
  EXPECT_EQ(FormatWeldLog(Run(table, options).log), first);
}

}  // namespace
}  // namespace gmaw
