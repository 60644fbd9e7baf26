// Reading spec.json (gmaw-spec/1): the paper's specification as shipped,
// the defaults, and every complaint naming its JSON path.

#include "gmaw/design/control_spec.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/core/errors.h"
#include "gmaw/core/json_file.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

ControlSpec ParseSpec(const std::string& text) {
  const JsonDocument document = JsonDocument::Parse(text, "spec.json");
  return ReadControlSpec(document.root());
}

// The message of the InputError that reading `text` throws.
std::string SpecErrorOf(const std::string& text) {
  try {
    ParseSpec(text);
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

const char* const kMinimal = R"({ "schema": "gmaw-spec/1",
  "short_circuit": { "settling_time_s": 125e-6, "ramp_A_per_s": 60000 },
  "arc": { "settling_time_s": 500e-6, "ramp_A_per_s": -20000 } })";

TEST(ControlSpec, ReadsThePapersSpecificationAsShipped) {
  const ControlSpec spec = ReadControlSpec(std::string(GMAW_SOURCE_DIR) + "/data/spec-paper.json");
  EXPECT_EQ(spec.control_rate_Hz, 100000);
  EXPECT_EQ(spec.computation_delay_samples, 1);
  EXPECT_EQ(spec.e_w_min_V, 0);
  EXPECT_EQ(spec.e_w_max_V, 100);
  EXPECT_EQ(spec.short_circuit.settling_time_s, 125e-6);
  EXPECT_EQ(spec.short_circuit.ramp_A_per_s, 60000);
  EXPECT_EQ(spec.arc.settling_time_s, 500e-6);
  EXPECT_EQ(spec.arc.ramp_A_per_s, -20000);
  EXPECT_EQ(spec.arc.settling_band, 0.05);
  EXPECT_EQ(spec.floor_current_A, 130);
  EXPECT_EQ(spec.switching.u_arc_threshold_V, 14.4);
}

TEST(ControlSpec, ReadsTheOptionalStepBoundsAndWritesThemBackOnlyWhenAsked) {
  const ControlSpec unbounded = ParseSpec(kMinimal);
  EXPECT_TRUE(std::isnan(unbounded.short_circuit.overshoot_max));
  EXPECT_TRUE(std::isnan(unbounded.arc.rise_time_max_s));
  EXPECT_FALSE(ControlSpecToJson(unbounded)["short_circuit"].contains("overshoot_max"));
  const ControlSpec bounded = ParseSpec(R"({ "schema": "gmaw-spec/1",
    "short_circuit": { "settling_time_s": 125e-6, "ramp_A_per_s": 60000,
                       "overshoot_max": 0.1, "rise_time_max_s": 40e-6 },
    "arc": { "settling_time_s": 500e-6, "ramp_A_per_s": -20000, "overshoot_max": 0 } })");
  EXPECT_EQ(bounded.short_circuit.overshoot_max, 0.1);
  EXPECT_EQ(bounded.short_circuit.rise_time_max_s, 40e-6);
  EXPECT_EQ(bounded.arc.overshoot_max, 0);
  EXPECT_TRUE(std::isnan(bounded.arc.rise_time_max_s));
  const nlohmann::ordered_json json = ControlSpecToJson(bounded);
  EXPECT_EQ(json["short_circuit"]["overshoot_max"], 0.1);
  EXPECT_EQ(json["short_circuit"]["rise_time_max_s"], 40e-6);
  EXPECT_FALSE(json["arc"].contains("rise_time_max_s"));
  const ControlSpec again = ParseSpec(json.dump());
  EXPECT_EQ(again.short_circuit.overshoot_max, 0.1);
  EXPECT_EQ(again.arc.overshoot_max, 0);
}

TEST(ControlSpec, RefusesStepBoundsOutsideTheirRangesNamingThePath) {
  const auto with = [](const std::string& key_value) {
    return R"({ "schema": "gmaw-spec/1",
      "short_circuit": { "settling_time_s": 125e-6, "ramp_A_per_s": 60000, )" +
           key_value + R"( },
      "arc": { "settling_time_s": 500e-6, "ramp_A_per_s": -20000 } })";
  };
  EXPECT_THAT(SpecErrorOf(with(R"("overshoot_max": -0.1)")), HasSubstr("$.short_circuit.overshoot_max"));
  EXPECT_THAT(SpecErrorOf(with(R"("overshoot_max": 11)")), HasSubstr("$.short_circuit.overshoot_max"));
  EXPECT_THAT(SpecErrorOf(with(R"("rise_time_max_s": 0)")), HasSubstr("$.short_circuit.rise_time_max_s"));
  EXPECT_THAT(SpecErrorOf(with(R"("rise_time_max_s": 1)")), HasSubstr("$.short_circuit.rise_time_max_s"));
  EXPECT_THAT(SpecErrorOf(with(R"("overshoot_maximum": 0.1)")), HasSubstr("overshoot_max"));
}

TEST(ControlSpec, ReadsTheLoopHealthBoundsOrTheirDefaultsAndRefusesOthers) {
  const ControlSpec defaults = ParseSpec(kMinimal);
  const LoopHealthSpec documented;
  EXPECT_EQ(defaults.loop_health.ramp_error_spread_max, documented.ramp_error_spread_max);
  EXPECT_EQ(defaults.loop_health.detection_latency_max_s, 100e-6);
  const auto with = [](const std::string& health) {
    return R"({ "schema": "gmaw-spec/1",
      "short_circuit": { "settling_time_s": 125e-6, "ramp_A_per_s": 60000 },
      "arc": { "settling_time_s": 500e-6, "ramp_A_per_s": -20000 },
      "loop_health": { )" + health + " } }";
  };
  const ControlSpec asked = ParseSpec(with(R"("ramp_error_spread_max": 0.02,
      "oscillation_rms_max_A": 0.5, "e_w_limit_fraction_max": 0, "detection_latency_max_s": 60e-6)"));
  EXPECT_EQ(asked.loop_health.ramp_error_spread_max, 0.02);
  EXPECT_EQ(asked.loop_health.oscillation_rms_max_A, 0.5);
  EXPECT_EQ(asked.loop_health.e_w_limit_fraction_max, 0);
  EXPECT_DOUBLE_EQ(asked.loop_health.detection_latency_max_s, 60e-6);
  const nlohmann::ordered_json json = ControlSpecToJson(asked);
  EXPECT_EQ(ParseSpec(json.dump()).loop_health.oscillation_rms_max_A, 0.5);
  EXPECT_THAT(SpecErrorOf(with(R"("ramp_error_spread_max": 0)")),
              HasSubstr("$.loop_health.ramp_error_spread_max"));
  EXPECT_THAT(SpecErrorOf(with(R"("e_w_limit_fraction_max": 1.5)")),
              HasSubstr("$.loop_health.e_w_limit_fraction_max"));
  EXPECT_THAT(SpecErrorOf(with(R"("detection_latency_max_s": 1)")),
              HasSubstr("$.loop_health.detection_latency_max_s"));
  EXPECT_THAT(SpecErrorOf(with(R"("oscillation_max_A": 1)")), HasSubstr("oscillation_rms_max_A"));
  EXPECT_THAT(SpecErrorOf(with(R"("detection_latency_max_us": 60)")),
              HasSubstr("takes SI units: expected \"detection_latency_max_s\""));
}

TEST(ControlSpec, ReadsTheScenariosOrTheirDefaultsAndRefusesOthers) {
  const ControlSpec defaults = ParseSpec(kMinimal);
  const ScenarioSpec documented;
  EXPECT_EQ(defaults.scenarios.converter_lag_s, documented.converter_lag_s);
  EXPECT_EQ(defaults.scenarios.converter_lag_s.size(), 3u);
  EXPECT_EQ(defaults.scenarios.peak_sensitivity_max, 3.0);
  const auto with = [](const std::string& scenarios) {
    return R"({ "schema": "gmaw-spec/1",
      "short_circuit": { "settling_time_s": 125e-6, "ramp_A_per_s": 60000 },
      "arc": { "settling_time_s": 500e-6, "ramp_A_per_s": -20000 },
      "scenarios": { )" + scenarios + " } }";
  };
  const ControlSpec asked = ParseSpec(with(R"("extra_delay_samples": 2,
      "converter_lag_s": [15e-6], "sensor_lag_s": [], "cable_L_H": 10e-6, "cable_L_fraction": 0.2, "combined": true,
      "parameter_intervals": false, "undetermined_points": 3, "peak_sensitivity_max": 2.5,
      "settling_time_factor_max": 2, "ramp_rate_error_max": 0.05)"));
  EXPECT_EQ(asked.scenarios.extra_delay_samples, 2);
  ASSERT_EQ(asked.scenarios.converter_lag_s.size(), 1u);
  EXPECT_DOUBLE_EQ(asked.scenarios.converter_lag_s[0], 15e-6);
  EXPECT_TRUE(asked.scenarios.sensor_lag_s.empty());
  EXPECT_DOUBLE_EQ(asked.scenarios.cable_L_H, 10e-6);
  EXPECT_EQ(asked.scenarios.cable_L_fraction, 0.2);
  EXPECT_FALSE(asked.scenarios.parameter_intervals);
  EXPECT_TRUE(asked.scenarios.combined);
  EXPECT_FALSE(defaults.scenarios.combined);
  EXPECT_EQ(asked.scenarios.undetermined_points, 3);
  EXPECT_EQ(asked.scenarios.peak_sensitivity_max, 2.5);
  EXPECT_EQ(asked.scenarios.settling_time_factor_max, 2);
  EXPECT_EQ(asked.scenarios.ramp_rate_error_max, 0.05);
  // Written out whole, read back the same.
  const ControlSpec back = ParseSpec(ControlSpecToJson(asked).dump());
  EXPECT_EQ(back.scenarios.converter_lag_s, asked.scenarios.converter_lag_s);
  EXPECT_EQ(back.scenarios.undetermined_points, 3);
  EXPECT_THAT(SpecErrorOf(with(R"("converter_lag_s": [10e-6, 2e-3])")),
              HasSubstr("$.scenarios.converter_lag_s[1]"));
  EXPECT_THAT(SpecErrorOf(with(R"("sensor_lag_s": 5e-6)")),
              HasSubstr("$.scenarios.sensor_lag_s"));
  EXPECT_THAT(SpecErrorOf(with(R"("extra_delay_samples": 1.5)")),
              HasSubstr("$.scenarios.extra_delay_samples"));
  EXPECT_THAT(SpecErrorOf(with(R"("cable_L_fraction": 1.5)")),
              HasSubstr("$.scenarios.cable_L_fraction"));
  EXPECT_THAT(SpecErrorOf(with(R"("cable_L_uH": 20)")),
              HasSubstr("did you mean \"cable_L_H\""));
  EXPECT_THAT(SpecErrorOf(with(R"("peak_sensitivity_max": 1.0)")),
              HasSubstr("$.scenarios.peak_sensitivity_max"));
  EXPECT_THAT(SpecErrorOf(with(R"("settling_time_factor_max": 0.5)")),
              HasSubstr("$.scenarios.settling_time_factor_max"));
  EXPECT_THAT(SpecErrorOf(with(R"("converter_lag_us": [10])")),
              HasSubstr("takes SI units: expected \"converter_lag_s\""));
  EXPECT_THAT(SpecErrorOf(with(R"("sensor_lags_s": [1e-6])")), HasSubstr("sensor_lag_s"));
}

TEST(ControlSpec, OmittedKeysTakeTheDocumentedDefaults) {
  const ControlSpec spec = ParseSpec(kMinimal);
  EXPECT_EQ(spec.control_rate_Hz, 100000);
  EXPECT_EQ(spec.computation_delay_samples, 1);
  EXPECT_EQ(spec.e_w_min_V, 0);
  EXPECT_EQ(spec.e_w_max_V, 100);
  EXPECT_EQ(spec.short_circuit.settling_band, 0.05);
  EXPECT_EQ(spec.arc.settling_band, 0.05);
  EXPECT_EQ(spec.floor_current_A, 0);
  EXPECT_EQ(spec.switching.u_arc_threshold_V, 14.4);
  EXPECT_EQ(spec.switching.gradient_filter_time_s, 20e-6);
  // "Significantly positive": a quarter of the short circuit's own ramp.
  EXPECT_EQ(spec.switching.short_circuit_gradient_A_per_s, 15000);
  EXPECT_EQ(spec.switching.arc_gradient_A_per_s, 0);
}

TEST(ControlSpec, WritesBackWhatItRead) {
  const ControlSpec spec = ReadControlSpec(std::string(GMAW_SOURCE_DIR) + "/data/spec-paper.json");
  const std::string text = DumpJson(ControlSpecToJson(spec));
  const ControlSpec again = ParseSpec(text);
  EXPECT_EQ(DumpJson(ControlSpecToJson(again)), text);
  EXPECT_EQ(again.floor_current_A, spec.floor_current_A);
  EXPECT_EQ(again.switching.short_circuit_gradient_A_per_s,
            spec.switching.short_circuit_gradient_A_per_s);
}

TEST(ControlSpec, RefusesAnotherSchemaNamingIt) {
  EXPECT_THAT(SpecErrorOf(R"({ "schema": "gmaw-gains/1" })"),
              HasSubstr("unknown schema \"gmaw-gains/1\""));
}

TEST(ControlSpec, AMissingSettlingTimeNamesItsPath) {
  EXPECT_THAT(SpecErrorOf(R"({ "schema": "gmaw-spec/1",
    "short_circuit": { "ramp_A_per_s": 60000 },
    "arc": { "settling_time_s": 500e-6, "ramp_A_per_s": -20000 } })"),
              HasSubstr("spec.json: $.short_circuit.settling_time_s: missing"));
}

TEST(ControlSpec, AKeyInAnotherUnitIsAUnitViolation) {
  EXPECT_THAT(SpecErrorOf(R"({ "schema": "gmaw-spec/1",
    "short_circuit": { "settling_time_s": 125e-6, "ramp_A_per_ms": 60 },
    "arc": { "settling_time_s": 500e-6, "ramp_A_per_s": -20000 } })"),
              HasSubstr("$.short_circuit.ramp_A_per_ms: gmaw-spec/1 takes SI units: "
                        "expected \"ramp_A_per_s\""));
  // Also for an optional key, which would otherwise fall back silently.
  EXPECT_THAT(SpecErrorOf(R"({ "schema": "gmaw-spec/1",
    "short_circuit": { "settling_time_s": 125e-6, "ramp_A_per_s": 60000 },
    "arc": { "settling_time_s": 500e-6, "ramp_A_per_s": -20000, "floor_current_kA": 0.13 } })"),
              HasSubstr("$.arc.floor_current_kA: gmaw-spec/1 takes SI units"));
}

TEST(ControlSpec, ValuesOutOfRangeNameTheirPaths) {
  const auto with = [](const std::string& top, const std::string& sc,
                       const std::string& arc) {
    return R"({ "schema": "gmaw-spec/1", )" + top +
           R"( "short_circuit": { "settling_time_s": 125e-6, "ramp_A_per_s": 60000 )" + sc +
           R"( }, "arc": { "settling_time_s": 500e-6, "ramp_A_per_s": -20000 )" + arc + " } }";
  };
  EXPECT_THAT(SpecErrorOf(with(R"("control_rate_Hz": -5,)", "", "")),
              HasSubstr("$.control_rate_Hz: expected a positive number"));
  EXPECT_THAT(SpecErrorOf(with(R"("control_rate_Hz": 33333.3,)", "", "")),
              HasSubstr("$.control_rate_Hz: expected a whole number of hertz"));
  EXPECT_THAT(SpecErrorOf(with(R"("computation_delay_samples": 0.5,)", "", "")),
              HasSubstr("$.computation_delay_samples: expected an integer"));
  EXPECT_THAT(SpecErrorOf(with(R"("e_w_limits_V": [100, 0],)", "", "")),
              HasSubstr("$.e_w_limits_V: expected min < max"));
  EXPECT_THAT(SpecErrorOf(with(R"("e_w_limits_V": [0],)", "", "")),
              HasSubstr("$.e_w_limits_V: expected [min, max]"));
  EXPECT_THAT(SpecErrorOf(with("", R"(, "settling_band": 5)", "")),
              HasSubstr("$.short_circuit.settling_band: expected a number in (0, 1)"));
  EXPECT_THAT(SpecErrorOf(with("", "", R"(, "floor_current_A": -1)")),
              HasSubstr("$.arc.floor_current_A: expected a number >= 0"));
  EXPECT_THAT(SpecErrorOf(with(R"("switching": { "u_arc_threshold_V": "14.4" },)", "", "")),
              HasSubstr("$.switching.u_arc_threshold_V: expected a number, found string"));
  EXPECT_THAT(SpecErrorOf(with(R"("switching": { "arc_gradient_A_per_s": 100 },)", "", "")),
              HasSubstr("$.switching.arc_gradient_A_per_s: expected a number <= 0"));
}

TEST(ControlSpec, RampsMustRiseInTheShortCircuitAndNotInTheArc) {
  EXPECT_THAT(SpecErrorOf(R"({ "schema": "gmaw-spec/1",
    "short_circuit": { "settling_time_s": 125e-6, "ramp_A_per_s": -60000 },
    "arc": { "settling_time_s": 500e-6, "ramp_A_per_s": -20000 } })"),
              HasSubstr("$.short_circuit.ramp_A_per_s: the short circuit's current must rise"));
  EXPECT_THAT(SpecErrorOf(R"({ "schema": "gmaw-spec/1",
    "short_circuit": { "settling_time_s": 125e-6, "ramp_A_per_s": 60000 },
    "arc": { "settling_time_s": 500e-6, "ramp_A_per_s": 20000 } })"),
              HasSubstr("$.arc.ramp_A_per_s: the arc's current must not rise"));
}

TEST(ControlSpec, ValidateNamesTheOffendingValues) {
  ControlSpec spec;
  spec.control_rate_Hz = 0;
  try {
    spec.Validate();
    FAIL() << "a zero control rate was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_THAT(error.what(), HasSubstr("control_rate_Hz = 0"));
  }
}

}  // namespace
}  // namespace gmaw
