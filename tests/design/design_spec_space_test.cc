// The design over the whole spec space: random specs in and around the
// documented ranges either design (meets_spec true or false) or are
// refused as input, never throw anything else and never take long; every
// control rate from 10 to 200 kHz is verified; an arc that re-ignites at
// or below its floor current does not crash the closed loop; a missed
// phase onset is a miss. Three suites (the random specs, the control
// rates, the edges), so that ctest runs the long sweeps side by side.

#include <cmath>
#include <exception>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/json_file.h"
#include "gmaw/core/random.h"
#include "gmaw/design/closed_loop_simulation.h"
#include "gmaw/design/control_spec.h"
#include "gmaw/design/controller_design.h"
#include "gmaw/design/time_response.h"
#include "testing/data_dir.h"
#include "testing/paper_inputs.h"

namespace gmaw {
namespace {

using testing::kData;
// A design of the spec space's corners takes some seconds with the
// shortened verification below; a hang, as a settling time of 1e6 s gave,
// is caught by the test's ctest TIMEOUT (tests/CMakeLists.txt), not by a
// clock in the test.

using testing::PaperModel;

// The whole design, with a shorter closed loop and Monte Carlo, and a
// robust search (the fallback for a phase that fails a scenario) of a
// tenth of its budget: these sweeps ask that every spec designs or is
// refused, in bounded time, not how good the minimax gets.
ControllerDesignOptions QuickDesign() {
  ControllerDesignOptions options;
  options.closed_loop.duration_s = 0.1;
  options.robustness.models = 32;
  options.robust_search.max_evaluations = 60;
  return options;
}

// 10^U(log10 lo, log10 hi).
double LogUniform(Random& random, double lo, double hi) {
  return std::pow(10.0, random.Uniform(std::log10(lo), std::log10(hi)));
}

// A spec drawn over the documented ranges, a few values a little outside.
nlohmann::json RandomSpec(Random& random) {
  const auto maybe_outside = [&](double value, double lo, double hi) {
    const double u = random.Uniform();
    return u < 0.05 ? lo * 0.5 : u > 0.95 ? hi * 2 : value;
  };
  nlohmann::json spec;
  spec["schema"] = "gmaw-spec/1";
  spec["control_rate_Hz"] =
      std::round(maybe_outside(LogUniform(random, 10e3, 200e3), 10e3, 200e3));
  spec["computation_delay_samples"] = static_cast<int>(random.Uniform(0, 3));
  const double e_min = random.Uniform(-20, 5);
  spec["e_w_limits_V"] = {e_min, e_min + LogUniform(random, 1, 500)};
  spec["short_circuit"] = {
      {"settling_time_s", maybe_outside(LogUniform(random, 1e-6, 10e-3), 1e-6, 10e-3)},
      {"settling_band", LogUniform(random, 0.001, 0.5)},
      {"ramp_A_per_s", maybe_outside(LogUniform(random, 1e3, 1e6), 1e3, 1e6)}};
  spec["arc"] = {{"settling_time_s", LogUniform(random, 1e-6, 50e-3)},
                 {"settling_band", LogUniform(random, 0.001, 0.5)},
                 {"ramp_A_per_s", -LogUniform(random, 1e3, 1e6)},
                 {"floor_current_A", random.Uniform(0, 400)}};
  spec["switching"] = {{"u_arc_threshold_V", random.Uniform(1, 40)},
                       {"gradient_filter_time_s", LogUniform(random, 1e-6, 1e-3)}};
  return spec;
}

enum class Outcome { kDesigned, kRefused, kOther };

Outcome Design(const nlohmann::json& spec_json, std::string* detail) {
  try {
    const JsonDocument document = JsonDocument::Parse(spec_json.dump(), "spec.json");
    const ControlSpec spec = ReadControlSpec(document.root());
    // The Monte Carlo runs the same code on other models (the tests of
    // robustness.h); the rates tried for an infeasible spec up to 4x.
    ControllerDesignOptions options = QuickDesign();
    options.assess_robustness = false;
    options.closed_loop.duration_s = 0.05;
    options.max_rate_factor = 4;
    DesignController(PaperModel(), spec, options);
    return Outcome::kDesigned;
  } catch (const InputError& error) {
    *detail = error.what();
    return Outcome::kRefused;
  } catch (const std::exception& error) {
    *detail = error.what();
    return Outcome::kOther;
  }
}

// Under AddressSanitizer each design runs several times slower: the
// sanitizer stage, which looks for memory and undefined-behaviour faults
// rather than for a rate or spec that misses, takes the first twelfth of
// the same seeded draws, and of the rates those that take the log's every
// path (45 kHz: the log at the control rate below 50 kHz, which 50 kHz
// does not divide; 200 kHz: a log every 4th period); a rate that misses
// and retunes is the next test's 20 kHz.
#if defined(GMAW_SANITIZER_BUILD)
constexpr int kRandomSpecs = 2;
constexpr double kControlRates_Hz[] = {45e3, 200e3};
#else
constexpr int kRandomSpecs = 24;
constexpr double kControlRates_Hz[] = {10e3, 20e3, 25e3, 40e3, 45e3, 50e3, 100e3, 200e3};
#endif

TEST(DesignSpecSpace, EveryRandomSpecDesignsOrIsRefusedInBoundedTime) {
  Random random(20261217);
  int designed = 0;
  for (int k = 0; k < kRandomSpecs; ++k) {
    const nlohmann::json spec = RandomSpec(random);
    std::string detail;
    const Outcome outcome = Design(spec, &detail);
    EXPECT_NE(outcome, Outcome::kOther) << spec.dump() << "\n" << detail;
    designed += outcome == Outcome::kDesigned;
  }
  EXPECT_GE(designed, kRandomSpecs / 2) << "most of the draws lie inside the ranges";
}

TEST(DesignControlRates, EveryControlRateFrom10To200kHzIsVerified) {
  for (const double rate : kControlRates_Hz) {
    ControlSpec spec = ReadControlSpec(kData + "spec-paper.json");
    spec.control_rate_Hz = rate;
    ControllerDesignOptions options = QuickDesign();
    options.assess_robustness = false;
    const ControllerDesign design = DesignController(PaperModel(), spec, options);
    ASSERT_TRUE(design.closed_loop) << rate;
    EXPECT_GT(design.closed_loop->results.short_circuit.phases, 0u) << rate;
    const double log_rate_Hz = design.closed_loop_options.log_rate_Hz;
    EXPECT_EQ(std::fmod(rate, log_rate_Hz), 0.0) << rate;
    EXPECT_GE(log_rate_Hz, std::min(rate, 50e3)) << rate;
  }
}

TEST(DesignControlRates, AShortCircuitTooFastForTheRateSaysTheFastestSettlingItAllows) {
  ControlSpec spec = ReadControlSpec(kData + "spec-paper.json");
  spec.control_rate_Hz = 20e3;  // 125 us is two and a half periods
  ControllerDesignOptions options = QuickDesign();
  options.assess_robustness = false;
  const ControllerDesign design = DesignController(PaperModel(), spec, options);
  EXPECT_FALSE(design.meets_spec);
  EXPECT_TRUE(std::isfinite(design.short_circuit.fastest_settling_time_s));
  EXPECT_GT(design.short_circuit.fastest_settling_time_s, spec.short_circuit.settling_time_s);
  EXPECT_NE(design.message.find("the fastest settling at 20000 Hz"), std::string::npos)
      << design.message;
  // Its switched loop is late too, after the retunes: the message says how
  // fast the designs tried got there.
  EXPECT_NE(design.message.find("at 20000 Hz the fastest switched-loop settling of "),
            std::string::npos)
      << design.message;
}

TEST(DesignControlRates, TheLogRateDividesTheControlRateAndIsAtLeastTheOneWanted) {
  EXPECT_EQ(ClosedLoopLogRate_Hz(100e3, 50e3), 50e3);
  EXPECT_EQ(ClosedLoopLogRate_Hz(200e3, 50e3), 50e3);
  EXPECT_EQ(ClosedLoopLogRate_Hz(120e3, 50e3), 60e3);
  EXPECT_EQ(ClosedLoopLogRate_Hz(45e3, 50e3), 45e3);
  EXPECT_EQ(ClosedLoopLogRate_Hz(10e3, 50e3), 10e3);
}

TEST(DesignSpecEdges, AnArcFloorAtOrAboveTheReignitionCurrentIsAMissNotACrash) {
  // Under the sanitizers the floor at the re-ignition current alone: the
  // one above it takes the same path.
#if defined(GMAW_SANITIZER_BUILD)
  for (const double floor_A : {250.0}) {
#else
  for (const double floor_A : {250.0, 300.0}) {
#endif
    ControlSpec spec = ReadControlSpec(kData + "spec-paper.json");
    spec.floor_current_A = floor_A;  // the run re-ignites at 250 A
    ControllerDesignOptions options = QuickDesign();
    options.assess_robustness = false;
    const ControllerDesign design = DesignController(PaperModel(), spec, options);
    ASSERT_TRUE(design.closed_loop);
    EXPECT_GT(design.closed_loop->results.arc.phases, 0u);
    EXPECT_FALSE(design.meets_spec) << "an arc without a ramp is not the ramp asked for";
  }
}

TEST(DesignSpecEdges, AMissedShortCircuitOnsetInTheMonteCarloIsAMissThatSaysWhatToChange) {
  ControlSpec spec = ReadControlSpec(kData + "spec-paper.json");
  // Half the ramp: a process whose arc voltage is 30 % below the model's
  // lets the arc's PID cut E_W before the gradient gets there, when the
  // gradient rule is alone (the voltage rule, N_S, would see the bridge).
  spec.switching.short_circuit_gradient_A_per_s = 30000;
  spec.switching.short_circuit_voltage_samples = 0;
  const ControllerDesign design = DesignController(PaperModel(), spec);
  ASSERT_TRUE(design.robustness);
  ASSERT_GT(design.robustness->short_circuit.models_missing_detections, 0u);
  EXPECT_FALSE(design.meets_spec);
  EXPECT_NE(design.message.find("short_circuit_gradient_A_per_s"), std::string::npos)
      << design.message;
}

TEST(DesignSpecSpace, ASettlingTimeSearchIsBoundedWhateverItsWindow) {
  // A stable second-order loop, followed over a window of a million samples.
  const TransferFunction loop{Polynomial::Constant(0.04), Polynomial({1.0, -1.6, 0.64}),
                              1e-5};
  SettlingOptions options;
  options.window_s = 10.0;
  options.horizon_s = 10.0;
  // 2^12 fine steps, then doubling strides: unbounded, it would run into
  // the test's TIMEOUT.
  const double settling_s = SettlingTime_s(loop, options);
  EXPECT_TRUE(std::isfinite(settling_s));
  EXPECT_LT(settling_s, 1e-3) << "the poles at 0.8 settle within a hundred samples";
}

}  // namespace
}  // namespace gmaw
