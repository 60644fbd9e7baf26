// What gmaw-design takes from its files: every value of spec.json,
// gains.json and model.json in its documented range, or refused with its
// JSON path and the range (exit 2); unknown keys refused with the nearest
// known key; and every key gmaw's own writers write accepted.

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "gmaw/core/json_keys.h"
#include "gmaw/design/control_spec.h"
#include "gmaw/design/pid_gains.h"
#include "gmaw/model/circuit_model.h"
#include "testing/scratch_dir.h"
#include "testing/data_dir.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

using testing::kData;

nlohmann::json PaperSpecJson() { return nlohmann::json::parse(ReadFile(kData + "spec-paper.json")); }

// The message of the InputError that reading `spec` throws, or "".
std::string SpecError(const nlohmann::json& spec) {
  try {
    const JsonDocument document = JsonDocument::Parse(spec.dump(), "spec.json");
    ReadControlSpec(document.root());
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

struct OutOfRange {
  nlohmann::json::json_pointer pointer;
  nlohmann::json value;
  std::string path;   // as the message names it
  std::string range;  // as the message prints it
};

TEST(SpecRanges, EachValueOutsideItsRangeIsRefusedWithItsPathAndRange) {
  const std::vector<OutOfRange> cases = {
      {"/control_rate_Hz"_json_pointer, 1, "$.control_rate_Hz", "[10000, 200000] Hz"},
      {"/control_rate_Hz"_json_pointer, 1e9, "$.control_rate_Hz", "[10000, 200000] Hz"},
      {"/e_w_limits_V/1"_json_pointer, 1e300, "$.e_w_limits_V[1]", "[-1000, 1000] V"},
      {"/short_circuit/settling_time_s"_json_pointer, 1e6, "$.short_circuit.settling_time_s",
       "[1e-06, 0.01] s"},
      {"/arc/settling_time_s"_json_pointer, 0.1, "$.arc.settling_time_s", "[1e-06, 0.05] s"},
      {"/short_circuit/ramp_A_per_s"_json_pointer, 1e300, "$.short_circuit.ramp_A_per_s",
       "[1000, 1000000] A/s"},
      {"/arc/ramp_A_per_s"_json_pointer, -1e300, "$.arc.ramp_A_per_s", "[-1000000, 0] A/s"},
      {"/arc/settling_band"_json_pointer, 1e-300, "$.arc.settling_band", "[0.001, 0.5]"},
      {"/arc/floor_current_A"_json_pointer, 1e300, "$.arc.floor_current_A", "[0, 1000] A"},
      {"/switching/u_arc_threshold_V"_json_pointer, 1e300, "$.switching.u_arc_threshold_V",
       "[1, 100] V"},
      {"/switching/gradient_filter_time_s"_json_pointer, 1.0,
       "$.switching.gradient_filter_time_s", "[0, 0.001] s"},
      {"/switching/short_circuit_gradient_A_per_s"_json_pointer, 1e-300,
       "$.switching.short_circuit_gradient_A_per_s", "[1, 10000000] A/s"},
      {"/switching/arc_gradient_A_per_s"_json_pointer, -1e300,
       "$.switching.arc_gradient_A_per_s", "[-10000000, 0] A/s"},
  };
  for (const OutOfRange& c : cases) {
    nlohmann::json spec = PaperSpecJson();
    spec[c.pointer] = c.value;
    const std::string error = SpecError(spec);
    EXPECT_THAT(error, HasSubstr(c.path + ": expected ")) << c.path;
    EXPECT_THAT(error, HasSubstr(c.range)) << c.path;
  }
}

TEST(SpecRanges, ELimitsCloserThanOneVoltAreRefused) {
  nlohmann::json spec = PaperSpecJson();
  spec["e_w_limits_V"] = {0, 5e-324};
  EXPECT_THAT(SpecError(spec), HasSubstr("$.e_w_limits_V: expected max - min >= 1 V"));
}

TEST(SpecRanges, TheEdgesOfEveryRangeAreAccepted) {
  for (const double rate : {10e3, 200e3}) {
    nlohmann::json spec = PaperSpecJson();
    spec["control_rate_Hz"] = rate;
    spec["short_circuit"]["settling_time_s"] = 10e-3;
    spec["arc"]["settling_time_s"] = 50e-3;
    spec["arc"]["floor_current_A"] = 1000;
    spec["e_w_limits_V"] = {-1000, 1000};
    EXPECT_EQ(SpecError(spec), "") << rate;
  }
}

TEST(SpecKeys, AnUnknownKeyIsRefusedWithTheNearestKnownOne) {
  nlohmann::json spec = PaperSpecJson();
  spec["short_circuit"]["overshoot_limit"] = 0.1;
  EXPECT_THAT(SpecError(spec), HasSubstr("$.short_circuit.overshoot_limit: unknown key; did you "
                                         "mean \"overshoot_max\"?"));
  spec = PaperSpecJson();
  spec["arc"]["settling_bands"] = 0.1;
  EXPECT_THAT(SpecError(spec), HasSubstr("$.arc.settling_bands: unknown key; did you "
                                         "mean \"settling_band\"?"));
  spec = PaperSpecJson();
  spec["swiching"] = nlohmann::json::object();
  EXPECT_THAT(SpecError(spec), HasSubstr("$.swiching: unknown key; did you mean \"switching\"?"));
  spec = PaperSpecJson();
  spec["switching"]["u_arc_treshold_V"] = 14.4;
  EXPECT_THAT(SpecError(spec), HasSubstr("did you mean \"u_arc_threshold_V\"?"));
}

TEST(SpecKeys, WhatTheDesignRecordsOfASpecReadsBack) {
  const ControlSpec spec = ReadControlSpec(kData + "spec-paper.json");
  const JsonDocument document =
      JsonDocument::Parse(ControlSpecToJson(spec).dump(), "design.json");
  EXPECT_EQ(ControlSpecToJson(ReadControlSpec(document.root())), ControlSpecToJson(spec));
}

TEST(JsonKeys, TheNearestKeyIsTheOneFewestEditsAway) {
  EXPECT_EQ(KeyEditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(KeyEditDistance("Kp", "kp"), 0u);
  EXPECT_EQ(NearestKnownKey("Ti", {"Kp", "Ti_s", "Td_s", "N"}), "Ti_s");
}

class FileRangesTest : public testing::ScratchDirTest {
 protected:
  FileRangesTest() : ScratchDirTest("design_input_ranges") {}

  // The message of the InputError that `read` throws on `json` written to a file.
  template <typename Read>
  std::string ErrorReading(const nlohmann::json& json, const Read& read) {
    const std::string path = Path("file.json");
    WriteFileAtomically(path, json.dump());
    try {
      read(path);
    } catch (const InputError& error) {
      return error.what();
    }
    return "";
  }
};

TEST_F(FileRangesTest, GainsThatOverflowTheControllerAreRefusedWithTheirRange) {
  const nlohmann::json paper = nlohmann::json::parse(ReadFile(kData + "gains-paper-5pct.json"));
  const auto read = [](const std::string& path) { ReadGainsFile(path); };
  nlohmann::json gains = paper;
  gains["short_circuit"]["Kp"] = 1e300;
  EXPECT_THAT(ErrorReading(gains, read),
              HasSubstr("$.short_circuit.Kp: expected a number in [0.0001, 10000] V/A"));
  gains = paper;
  gains["arc"]["Ti_s"] = 1e-300;
  EXPECT_THAT(ErrorReading(gains, read),
              HasSubstr("$.arc.Ti_s: expected a number in [1e-07, 10] s"));
  gains = paper;
  gains["arc"]["Tf_s"] = 1e-4;
  EXPECT_THAT(ErrorReading(gains, read), HasSubstr("$.arc.Tf_s: unknown key; did you mean"));
  EXPECT_EQ(ErrorReading(paper, read), "") << "the paper's gains, with their description";
}

TEST_F(FileRangesTest, ModelValuesThatOverflowTheSimulationAreRefusedWithTheirRange) {
  const nlohmann::json paper = nlohmann::json::parse(ReadFile(kData + "model-paper.json"));
  const auto read = [](const std::string& path) { ReadCircuitModel(path); };
  nlohmann::json model = paper;
  model["short_circuit"]["parameters"]["R2_ohm"] = 1e300;
  EXPECT_THAT(ErrorReading(model, read),
              HasSubstr("$.short_circuit.parameters.R2_ohm: expected a number in [1e-06, 10] ohm"));
  model = paper;
  model["known"]["L_H"] = 1e-300;
  EXPECT_THAT(ErrorReading(model, read), HasSubstr("$.known.L_H: expected a number in"));
  model = paper;
  model["arc"]["parameters"]["E_ac"] = 11;
  EXPECT_THAT(ErrorReading(model, read),
              HasSubstr("$.arc.parameters.E_ac: unknown key; did you mean \"E_ac_V\"?"));
  EXPECT_EQ(ErrorReading(paper, read), "") << "the paper's model, with its description";
}

TEST_F(FileRangesTest, EveryKeyGmawIdentWritesIsAccepted) {
  // The layout of ident/model_file.cc's ModelFileJson.
  nlohmann::json model = nlohmann::json::parse(ReadFile(kData + "model-paper.json"));
  for (const char* phase : {"short_circuit", "arc"}) {
    for (const char* key : {"std_error", "relative_std_error", "ci95", "correlation", "fit",
                            "residuals", "excluded", "solver"}) {
      model[phase][key] = nlohmann::json::object();
    }
    model[phase]["warnings"] = nlohmann::json::array();
  }
  model["fit"] = nlohmann::json::object();
  model["identification"] = nlohmann::json::object();
  model["sources"] = nlohmann::json::array();
  model["validation"] = nlohmann::json::array();
  EXPECT_EQ(ErrorReading(model, [](const std::string& path) { ReadCircuitModel(path); }), "");
}

}  // namespace
}  // namespace gmaw
