// The firmware's controller table made from gains and spec, and its JSON
// form in design.json ($.controller), which must bring back the very same
// floats so that the generated header is the table that was verified.

#include "gmaw/design/controller_config.h"

#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/core/errors.h"
#include "gmaw/core/json_file.h"
#include "testing/data_dir.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

using testing::kData;

ControllerConfig PaperConfig() {
  return MakeControllerConfig(ReadGainsFile(kData + "gains-paper-5pct.json"),
                              ReadControlSpec(kData + "spec-paper.json"));
}

bool SameBits(const ControllerConfig& a, const ControllerConfig& b) {
  // The struct is floats and one uint32 with no padding between them.
  static_assert(sizeof(ControllerConfig) % sizeof(float) == 0);
  return std::memcmp(&a, &b, sizeof a) == 0;
}

ControllerConfig FromText(const std::string& text) {
  const JsonDocument document = JsonDocument::Parse(text, "design.json");
  return ControllerConfigFromJson(document.root());
}

std::string ConfigErrorOf(const nlohmann::ordered_json& json) {
  try {
    FromText(DumpJson(json));
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(ControllerConfig, CarriesTheSpecAtTheControlRate) {
  const ControllerConfig c = PaperConfig();
  EXPECT_EQ(c.control_rate_Hz, 100000u);
  EXPECT_EQ(c.sample_time_s, 1e-5f);
  EXPECT_EQ(c.computation_delay_samples, 1u);
  EXPECT_EQ(c.e_w_min_V, 0.0f);
  EXPECT_EQ(c.e_w_max_V, 100.0f);
  // 60 A/ms and -20 A/ms over 10 us.
  EXPECT_EQ(c.short_circuit.ramp_A_per_sample, 0.6f);
  EXPECT_EQ(c.arc.ramp_A_per_sample, -0.2f);
  EXPECT_EQ(c.arc_floor_current_A, 130.0f);
  EXPECT_EQ(c.detector.u_arc_threshold_V, 14.4f);
  // tau = 20 us at T = 10 us: a_g = 2/3, b_g = 1/(30 us).
  EXPECT_EQ(c.detector.gradient_a, static_cast<float>(2.0 / 3.0));
  EXPECT_EQ(c.detector.gradient_b_per_s, static_cast<float>(1.0 / 30e-6));
  EXPECT_EQ(c.detector.short_circuit_gradient_A_per_s, 15000.0f);
}

TEST(ControllerConfig, CarriesEachPhasesGainsAsTheStepUsesThem) {
  const ControllerConfig c = PaperConfig();
  // The paper's table "gains": short circuit Kp 4.25, Ti 6.296 ms, Td
  // 1.176 ms; arc Kp 1.55, Ti 1.107 ms, Td 1.613 ms; N = 10.
  const double T = 1e-5;
  EXPECT_EQ(c.short_circuit.pid.Kp, 4.25f);
  EXPECT_EQ(c.short_circuit.pid.b_i, static_cast<float>(4.25 * T / 6.296e-3));
  EXPECT_EQ(c.short_circuit.pid.a_d, static_cast<float>(1.176e-3 / (1.176e-3 + 10 * T)));
  EXPECT_EQ(c.arc.pid.Kp, 1.55f);
  EXPECT_EQ(c.arc.pid.b_d,
            static_cast<float>(1.55 * 10 * 1.613e-3 / (1.613e-3 + 10 * T)));
}

TEST(ControllerConfig, JsonBringsBackTheSameBits) {
  for (const char* gains : {"gains-paper-5pct.json", "gains-paper-10pct.json"}) {
    const ControllerConfig c = MakeControllerConfig(
        ReadGainsFile(kData + gains), ReadControlSpec(kData + "spec-paper.json"));
    const std::string text = DumpJson(ControllerConfigToJson(c));
    EXPECT_TRUE(SameBits(FromText(text), c)) << gains << ":\n" << text;
    // And the same text again: design.json is deterministic.
    EXPECT_EQ(DumpJson(ControllerConfigToJson(FromText(text))), text);
  }
}

TEST(ControllerConfig, NamesItsDiscretisation) {
  const nlohmann::ordered_json json = ControllerConfigToJson(PaperConfig());
  EXPECT_EQ(json["discretisation"], "backward difference");
  nlohmann::ordered_json tustin = json;
  tustin["discretisation"] = "tustin";
  EXPECT_THAT(ConfigErrorOf(tustin), HasSubstr("$.discretisation: unknown discretisation \"tustin\""));
}

TEST(ControllerConfig, RefusesANumberThatIsNotExactlyAFloat) {
  // 0.1 has no exact float: rounding it would give a table nobody verified.
  nlohmann::ordered_json json = ControllerConfigToJson(PaperConfig());
  json["arc"]["b_i"] = 0.1;
  EXPECT_THAT(ConfigErrorOf(json), HasSubstr("design.json: $.arc.b_i: expected a single-precision"));
}

TEST(ControllerConfig, RefusesAMissingKeyOrAnUnusableTable) {
  nlohmann::ordered_json json = ControllerConfigToJson(PaperConfig());
  json["detector"].erase("gradient_a");
  EXPECT_THAT(ConfigErrorOf(json), HasSubstr("$.detector.gradient_a: missing"));
  json = ControllerConfigToJson(PaperConfig());
  json["e_w_limits_V"] = {100.0, 0.0};
  EXPECT_THAT(ConfigErrorOf(json), HasSubstr("not a usable controller table"));
  json = ControllerConfigToJson(PaperConfig());
  json["short_circuit"]["a_d"] = 1.0;  // derivative filter on the unit circle
  EXPECT_THAT(ConfigErrorOf(json), HasSubstr("not a usable controller table"));
}

TEST(ControllerConfig, RefusesACountOrRateBeyondTheFirmwares32BitsInsteadOfWrappingIt) {
  nlohmann::ordered_json json = ControllerConfigToJson(PaperConfig());
  json["computation_delay_samples"] = 4294967296ull;  // 2^32, which a uint32 holds as 0
  EXPECT_THAT(ConfigErrorOf(json), HasSubstr("design.json: $.computation_delay_samples: expected an "
                                       "integer in [0, 4294967295], found 4294967296"));
  json = ControllerConfigToJson(PaperConfig());
  json["computation_delay_samples"] = 2.5;
  EXPECT_THAT(ConfigErrorOf(json), HasSubstr("$.computation_delay_samples: expected an integer"));
  json = ControllerConfigToJson(PaperConfig());
  json["control_rate_Hz"] = 4294967296ull + 100000;
  EXPECT_THAT(ConfigErrorOf(json), HasSubstr("$.control_rate_Hz: expected an integer in [1, "
                                       "4294967295]"));
}

TEST(ControllerConfig, RefusesInvalidGains) {
  SwitchedPidGains gains = ReadGainsFile(kData + "gains-paper-5pct.json");
  gains.arc.Kp = 0;
  EXPECT_THROW(MakeControllerConfig(gains, ControlSpec{}), std::invalid_argument);
}

TEST(ExactFloatLiteral, ReadsBackAsTheSameFloat) {
  for (const float value :
       {0.0f, 1.0f, -1.0f, 0.1f, 4.25f, 1e-5f, 2.0f / 3.0f, 33333.332f,
        std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::max(),
        -std::numeric_limits<float>::max()}) {
    const std::string literal = ExactFloatLiteral(value);
    ASSERT_EQ(literal.back(), 'f') << literal;
    const float back = std::strtof(literal.c_str(), nullptr);
    EXPECT_EQ(std::memcmp(&back, &value, sizeof value), 0) << literal;
  }
  EXPECT_THROW(ExactFloatLiteral(std::numeric_limits<float>::infinity()),
               std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
