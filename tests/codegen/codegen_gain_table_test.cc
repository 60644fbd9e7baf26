// What goes into the firmware's gain table: the design's floats to the
// last bit, its provenance, the E_W limits as duty; and the designs the
// firmware cannot run. The golden header itself is compiled in here, so
// its static_asserts hold and its table is checked against the host's.

#include "gmaw/codegen/gain_table.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "golden/gain_table-fixture-paper-5pct.hpp"
#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "testing/data_dir.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

using testing::kData;
const std::string kGainTableFixture =
    std::string(GMAW_SOURCE_DIR) + "/tests/golden/design-fixture-paper-5pct.json";

ControllerConfig PaperConfig() {
  return MakeControllerConfig(ReadGainsFile(kData + "gains-paper-5pct.json"),
                              ReadControlSpec(kData + "spec-paper.json"));
}

bool SameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The float a literal such as "0x1.1p+2f" denotes.
float LiteralValue(const std::string& literal) { return std::strtof(literal.c_str(), nullptr); }

// The fixture with one change, written to a scratch file.
std::string FixtureWith(const std::function<void(nlohmann::ordered_json&)>& change) {
  nlohmann::ordered_json design = nlohmann::ordered_json::parse(ReadFile(kGainTableFixture));
  change(design);
  static int count = 0;
  const std::string path = ::testing::TempDir() + "codegen_design_" + std::to_string(::getpid()) +
                           "_" + std::to_string(++count) + ".json";
  WriteFileAtomically(path, DumpJson(design));
  return path;
}

std::string ErrorReading(const std::string& path) {
  try {
    ReadGainTableSource(path);
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(GainTableValues, WritesEveryCoefficientAsALiteralOfExactlyTheDesignsFloat) {
  const GainTableSource source = ReadGainTableSource(kGainTableFixture);
  const TemplateValues values = GainTableValues(source, TemplateMachine(), "gmaw-codegen test");
  const ControllerConfig& c = source.controller;
  const std::pair<const char*, float> fields[] = {
      {"sample_time_s", c.sample_time_s},
      {"e_w_min_V", c.e_w_min_V},
      {"e_w_max_V", c.e_w_max_V},
      {"short_circuit_Kp", c.short_circuit.pid.Kp},
      {"short_circuit_b_i", c.short_circuit.pid.b_i},
      {"short_circuit_a_d", c.short_circuit.pid.a_d},
      {"short_circuit_b_d", c.short_circuit.pid.b_d},
      {"short_circuit_ramp_A_per_sample", c.short_circuit.ramp_A_per_sample},
      {"arc_Kp", c.arc.pid.Kp},
      {"arc_b_i", c.arc.pid.b_i},
      {"arc_a_d", c.arc.pid.a_d},
      {"arc_b_d", c.arc.pid.b_d},
      {"arc_ramp_A_per_sample", c.arc.ramp_A_per_sample},
      {"arc_floor_current_A", c.arc_floor_current_A},
      {"u_arc_threshold_V", c.detector.u_arc_threshold_V},
      {"detector_gradient_a", c.detector.gradient_a},
      {"detector_gradient_b_per_s", c.detector.gradient_b_per_s},
      {"detector_short_circuit_gradient_A_per_s", c.detector.short_circuit_gradient_A_per_s},
      {"detector_arc_gradient_A_per_s", c.detector.arc_gradient_A_per_s},
  };
  for (const auto& [name, value] : fields) {
    ASSERT_TRUE(values.count(name)) << name;
    EXPECT_THAT(values.at(name), HasSubstr("0x")) << name << " is not a hexadecimal literal";
    EXPECT_TRUE(SameBits(LiteralValue(values.at(name)), value)) << name << " = " << values.at(name);
  }
  EXPECT_EQ(values.at("control_rate_Hz"), std::to_string(c.control_rate_Hz));
  EXPECT_EQ(values.at("discretisation"), controller::kDiscretisation);
}

TEST(GainTableValues, GivesTheE_WLimitsAsDutyAtTheFullDutyVoltage) {
  GainTableSource source = ReadGainTableSource(kGainTableFixture);
  source.controller.e_w_min_V = 10.0f;
  source.controller.e_w_max_V = 90.0f;
  const TemplateValues values = GainTableValues(source, TemplateMachine(), "t");
  EXPECT_EQ(LiteralValue(values.at("duty_min")), 0.05f);
  EXPECT_EQ(LiteralValue(values.at("duty_max")), 0.45f);
  EXPECT_EQ(LiteralValue(values.at("full_duty_e_w_V")), 200.0f);
}

TEST(GainTableSource, CarriesTheHashesOfTheDesignTheModelAndTheSpec) {
  const GainTableSource source = ReadGainTableSource(kGainTableFixture);
  EXPECT_EQ(source.design_sha256, Sha256OfFile(kGainTableFixture));
  EXPECT_EQ(source.model_sha256, Sha256OfFile(kData + "model-paper.json"));
  EXPECT_EQ(source.spec_sha256, Sha256OfFile(kData + "spec-paper.json"));
  EXPECT_TRUE(source.meets_spec);
}

TEST(GainTableSource, NamesTheJsonPathOfAMissingOrMalformedKey) {
  EXPECT_THAT(ErrorReading(FixtureWith([](auto& d) { d["model"].erase("sha256"); })),
              HasSubstr("$.model"));
  EXPECT_THAT(ErrorReading(FixtureWith([](auto& d) { d["spec"]["sha256"] = "not-a-hash"; })),
              HasSubstr("$.spec.sha256"));
  EXPECT_THAT(ErrorReading(FixtureWith([](auto& d) { d["meets_spec"] = "yes"; })),
              HasSubstr("$.meets_spec"));
  EXPECT_THAT(ErrorReading(FixtureWith([](auto& d) { d["controller"]["arc"].erase("b_d"); })),
              HasSubstr("$.controller.arc"));
}

TEST(GainTableSource, RefusesADocumentOfAnotherSchema) {
  EXPECT_THAT(ErrorReading(FixtureWith([](auto& d) { d["schema"] = "gmaw-gains/1"; })),
              HasSubstr("gmaw-gains/1"));
}

TEST(GainTableRefusal, AcceptsLimitsWithinTheConvertersHalfDuty) {
  EXPECT_EQ(GainTableRefusal(ReadGainTableSource(kGainTableFixture), TemplateMachine()), "");
}

TEST(GainTableRefusal, RefusesLimitsThatNeedMoreThanHalfDuty) {
  GainTableSource source = ReadGainTableSource(kGainTableFixture);
  source.controller.e_w_max_V = 120.0f;
  EXPECT_THAT(GainTableRefusal(source, TemplateMachine()), HasSubstr("0.6"));
}

TEST(GainTableRefusal, RefusesLimitsOutsideTheMachinesOwnDutyLimits) {
  GainTableSource source = ReadGainTableSource(kGainTableFixture);
  MachineDescription machine = TemplateMachine();
  machine.duty_min = 0.1;  // the converter cannot go below 20 V
  EXPECT_THAT(GainTableRefusal(source, machine), HasSubstr("[0.1, 0.5]"));
}

TEST(GainTableRefusal, RefusesADesignForAnotherControlRateThanTheMachines) {
  const GainTableSource source = ReadGainTableSource(kGainTableFixture);
  EXPECT_THAT(GainTableRefusal(source, TemplateMachine(50e3)), HasSubstr("not the machine's"));
}

TEST(GainTableRefusal, RefusesARateTheTimersSixteenBitsCannotTime) {
  GainTableSource source = ReadGainTableSource(kGainTableFixture);
  source.controller.control_rate_Hz = 99'999;  // 840.004 clocks: ARR 840, 0.001 % fast
  EXPECT_EQ(GainTableRefusal(source, TemplateMachine(99'999)), "");
  source.controller.control_rate_Hz = 1'000;  // ARR 84000: beyond 16 bits
  EXPECT_THAT(GainTableRefusal(source, TemplateMachine(1'000)), HasSubstr("1000 Hz"));
}

// The golden header, compiled: its static_asserts passed, and its table
// is the one the host makes from the same gains and spec.
TEST(GoldenGainTable, HoldsTheTableTheHostMakesFromThePaperGains) {
  const ControllerConfig host = PaperConfig();
  const ControllerConfig& table = fw::gain_table::kControllerConfig;
  static_assert(sizeof(ControllerConfig) % sizeof(float) == 0);
  EXPECT_EQ(std::memcmp(&host, &table, sizeof host), 0);
}

TEST(GoldenGainTable, StatesItsRateSampleTimeDiscretisationAndDutyLimits) {
  const ControlSpec spec = ReadControlSpec(kData + "spec-paper.json");
  EXPECT_EQ(fw::gain_table::kControlRate_Hz, spec.control_rate_Hz);
  EXPECT_EQ(fw::gain_table::kSampleTime_s, static_cast<float>(spec.sample_time_s()));
  EXPECT_STREQ(fw::gain_table::kDiscretisation, controller::kDiscretisation);
  EXPECT_EQ(fw::gain_table::kDutyMin, static_cast<float>(spec.e_w_min_V / 200.0));
  EXPECT_EQ(fw::gain_table::kDutyMax, static_cast<float>(spec.e_w_max_V / 200.0));
  EXPECT_STREQ(fw::gain_table::kModelSha256, Sha256OfFile(kData + "model-paper.json").c_str());
}

}  // namespace
}  // namespace gmaw
