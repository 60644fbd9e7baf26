// gmaw-codegen on a scheduled design (design.json's $.schedule): every
// grid point read, checked against its gains and the top-level
// controller, written into kSchedule to the bit; the refusals of a
// schedule that misses its spec (exit 3, the header untouched) and of
// points that are not what was verified (InputError, exit 2); and the
// machine's set-point input in the header.
//
// The fixture is the codegen fixture design (tests/golden/design-fixture-
// paper-5pct.json) with a schedule of three points over the wire feed,
// whose gains are scaled copies of the paper's and whose controllers
// MakeControllerConfig makes from them under the same spec, as the
// contract asks of gmaw-design.

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/codegen/gain_table.h"
#include "gmaw/codegen/gain_table_codegen.h"
#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/json_file.h"
#include "gmaw/core/output_files.h"
#include "testing/data_dir.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kScheduleBaseDesign =
    std::string(GMAW_SOURCE_DIR) + "/tests/golden/design-fixture-paper-5pct.json";

// The grid: 4, 7 and 10 m/min, the paper's gains scaled in Kp (and in
// Td for the short circuit), 7 m/min the paper's own.
constexpr double kScheduleSetPoints[] = {4, 7, 10};
constexpr double kScheduleScales[] = {0.85, 1.0, 1.2};

SwitchedPidGains ScheduleFixtureGains(double scale) {
  SwitchedPidGains gains = ReadGainsFile(testing::kData + "gains-paper-5pct.json");
  gains.short_circuit.Kp *= scale;
  gains.short_circuit.Td_s *= scale;
  gains.arc.Kp *= scale;
  return gains;
}

ControllerConfig ScheduleFixtureController(std::size_t i) {
  return MakeControllerConfig(ScheduleFixtureGains(kScheduleScales[i]),
                              ReadControlSpec(testing::kData + "spec-paper.json"));
}

nlohmann::ordered_json ScheduleFixtureJson() {
  nlohmann::ordered_json design =
      nlohmann::ordered_json::parse(ReadFile(kScheduleBaseDesign));
  nlohmann::ordered_json schedule;
  schedule["variable"] = "wire_feed_speed";
  schedule["unit"] = "m/min";
  schedule["interpolation"] = "linear in the set-point, each coefficient (gain_schedule.h)";
  schedule["grid"] = {4, 7, 10};
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < 3; ++i) {
    const SwitchedPidGains gains = ScheduleFixtureGains(kScheduleScales[i]);
    nlohmann::ordered_json point;
    point["set_point"] = kScheduleSetPoints[i];
    point["short_circuit"]["gains"] = PidGainsToJson(gains.short_circuit);
    point["arc"]["gains"] = PidGainsToJson(gains.arc);
    point["controller"] = ControllerConfigToJson(ScheduleFixtureController(i));
    point["closed_loop"] = {{"didt_error", {{"short_circuit", 0.01}, {"arc", 0.02}}},
                            {"meets_spec", true}};
    point["meets_spec"] = true;
    point["message"] = "meets the spec";
    points.push_back(point);
  }
  schedule["points"] = points;
  nlohmann::ordered_json between = nlohmann::ordered_json::array();
  for (const auto& [s, from, to] : {std::tuple{5.5, 4, 7}, std::tuple{8.5, 7, 10}}) {
    between.push_back({{"set_point", s},
                       {"from", from},
                       {"to", to},
                       {"weight", 0.5},
                       {"short_circuit", {{"meets_spec", true}}},
                       {"arc", {{"meets_spec", true}}},
                       {"meets_spec", true}});
  }
  schedule["between"] = between;
  schedule["ramp"] = {{"from", 4}, {"to", 10}, {"duration_s", 0.5}, {"meets_spec", true}};
  schedule["meets_spec"] = true;
  schedule["message"] = "every point, every check between and the ramp meet the spec";
  design["schedule"] = schedule;
  return design;
}

// The fixture with one change, in a scratch file.
std::string ScheduleFixtureWith(const std::function<void(nlohmann::ordered_json&)>& change) {
  nlohmann::ordered_json design = ScheduleFixtureJson();
  change(design);
  static int count = 0;
  const std::string path = ::testing::TempDir() + "codegen_schedule_" +
                           std::to_string(::getpid()) + "_" + std::to_string(++count) + ".json";
  WriteFileAtomically(path, DumpJson(design));
  return path;
}

std::string ScheduleFixture() {
  return ScheduleFixtureWith([](nlohmann::ordered_json&) {});
}

std::string ScheduleErrorReading(const std::string& path) {
  try {
    ReadGainTableSource(path);
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

bool ScheduleSameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A scratch firmware tree with the template and a header that must stay
// as it is unless codegen writes one.
constexpr char kScheduleSentinelHeader[] = "// the previous header\n";
std::string ScheduleFirmwareDir() {
  static int count = 0;
  const std::string dir = ::testing::TempDir() + "codegen_schedule_fw_" +
                          std::to_string(::getpid()) + "_" + std::to_string(++count);
  std::filesystem::create_directories(dir + "/templates");
  std::filesystem::create_directories(dir + "/generated");
  WriteFileAtomically(dir + "/templates/gain_table.hpp.in",
                      ReadFile(DefaultFirmwareDir() + "/templates/gain_table.hpp.in"));
  WriteFileAtomically(dir + "/generated/gain_table.hpp", kScheduleSentinelHeader);
  return dir;
}

CodegenSummary ScheduleGenerate(const std::string& design, const std::string& dir,
                                bool allow_miss = false) {
  CodegenOptions options;
  options.design_path = design;
  options.firmware_dir = dir;
  options.allow_miss = allow_miss;
  return GenerateGainTable(options);
}

TEST(CodegenSchedule, ReadsEveryGridPointsGainsToTheBit) {
  const GainTableSource source = ReadGainTableSource(ScheduleFixture());
  ASSERT_TRUE(source.schedule.has_value());
  EXPECT_EQ(source.schedule->variable, "wire_feed_speed");
  EXPECT_EQ(source.schedule->unit, "m/min");
  EXPECT_TRUE(source.schedule->meets_spec);
  ASSERT_EQ(source.schedule->points.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const controller::ScheduledGains& p = source.schedule->points[i];
    const ControllerConfig made = ScheduleFixtureController(i);
    EXPECT_EQ(p.set_point, static_cast<float>(kScheduleSetPoints[i]));
    EXPECT_TRUE(ScheduleSameBits(p.short_circuit.pid.Kp, made.short_circuit.pid.Kp));
    EXPECT_TRUE(ScheduleSameBits(p.short_circuit.pid.b_d, made.short_circuit.pid.b_d));
    EXPECT_TRUE(ScheduleSameBits(p.arc.pid.b_i, made.arc.pid.b_i));
    EXPECT_TRUE(ScheduleSameBits(p.arc.ramp_A_per_sample, made.arc.ramp_A_per_sample));
    EXPECT_TRUE(ScheduleSameBits(p.arc_floor_current_A, made.arc_floor_current_A));
  }
  // The points differ where the schedule says.
  EXPECT_LT(source.schedule->points[0].arc.pid.Kp, source.schedule->points[2].arc.pid.Kp);
  EXPECT_EQ(ScheduledPoints(source).size(), 3u);
}

TEST(CodegenSchedule, WritesTheScheduleIntoTheHeaderWithHexExactFloats) {
  const std::string dir = ScheduleFirmwareDir();
  const std::string design = ScheduleFixture();
  const CodegenSummary summary = ScheduleGenerate(design, dir);
  ASSERT_TRUE(summary.ok()) << summary.message;
  const std::string header = ReadFile(summary.header_path);
  EXPECT_THAT(header, HasSubstr("inline constexpr bool kScheduled = true;"));
  EXPECT_THAT(header, HasSubstr("kScheduleVariable[] = \"wire_feed_speed\";"));
  EXPECT_THAT(header, HasSubstr("kScheduleUnit[] = \"m/min\";"));
  EXPECT_THAT(header, HasSubstr("kScheduleSize = 3;"));
  EXPECT_THAT(header, HasSubstr("static_assert(sizeof(kSchedule) / sizeof(kSchedule[0]) == "
                                "kScheduleSize &&\n                  controller::ScheduleIsValid"));
  for (std::size_t i = 0; i < 3; ++i) {
    const ControllerConfig made = ScheduleFixtureController(i);
    EXPECT_THAT(header, HasSubstr("{.set_point = " +
                                  ExactFloatLiteral(static_cast<float>(kScheduleSetPoints[i]))));
    EXPECT_THAT(header, HasSubstr(".Kp = " + ExactFloatLiteral(made.short_circuit.pid.Kp)));
    EXPECT_THAT(header, HasSubstr(".Kp = " + ExactFloatLiteral(made.arc.pid.Kp)));
  }
  EXPECT_THAT(header, HasSubstr("3 points over the wire_feed_speed at 4, 7, 10 m/min"));
  // The same design, the same bytes: a second run leaves the header.
  EXPECT_EQ(ScheduleGenerate(design, dir).status, CodegenStatus::kUnchanged);
}

TEST(CodegenSchedule, AnUnscheduledDesignHasTheOnePointOfItsController) {
  const GainTableSource source = ReadGainTableSource(kScheduleBaseDesign);
  EXPECT_FALSE(source.schedule.has_value());
  const auto points = ScheduledPoints(source);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].set_point, 0.0f);
  EXPECT_TRUE(ScheduleSameBits(points[0].short_circuit.pid.Kp, source.controller.short_circuit.pid.Kp));
  EXPECT_TRUE(ScheduleSameBits(points[0].arc_floor_current_A, source.controller.arc_floor_current_A));
  const TemplateValues values = GainTableValues(source, TemplateMachine(), "gmaw-codegen test");
  EXPECT_EQ(values.at("scheduled"), "false");
  EXPECT_EQ(values.at("schedule_size"), "1");
  EXPECT_EQ(values.at("schedule_unit"), "");
}

TEST(CodegenSchedule, WritesTheMachinesSetPointInputAndItsFilter) {
  const GainTableSource source = ReadGainTableSource(ScheduleFixture());
  MachineDescription machine = TemplateMachine();
  const TemplateValues defaults = GainTableValues(source, machine, "gmaw-codegen test");
  EXPECT_EQ(defaults.at("set_point_adc_channel"), "3u");
  EXPECT_EQ(defaults.at("set_point_pin"), "PA3");
  EXPECT_EQ(defaults.at("set_point_gpio_port"), "0u");
  EXPECT_EQ(defaults.at("set_point_gpio_pin"), "3u");
  EXPECT_EQ(defaults.at("set_point_reading_periods"), "100u");
  // a = T_s / (tau + T_s) = 1 ms / 21 ms, rounded once.
  EXPECT_EQ(defaults.at("set_point_filter_a"), ExactFloatLiteral(static_cast<float>(1.0 / 21.0)));
  EXPECT_EQ(defaults.at("set_point_deadband"), ExactFloatLiteral(0.02f));
  machine.set_point_input = {.adc_channel = 9, .pin = "PB1", .per_count = 0.01,
                             .offset_counts = 12, .sample_rate_Hz = 500,
                             .time_constant_s = 0.0, .deadband = 0.05};
  machine.set_point_input_given = true;
  const TemplateValues given = GainTableValues(source, machine, "gmaw-codegen test");
  EXPECT_EQ(given.at("set_point_adc_channel"), "9u");
  EXPECT_EQ(given.at("set_point_gpio_port"), "1u");
  EXPECT_EQ(given.at("set_point_gpio_pin"), "1u");
  EXPECT_EQ(given.at("set_point_reading_periods"), "200u");
  EXPECT_EQ(given.at("set_point_filter_a"), ExactFloatLiteral(1.0f));  // no lag
  EXPECT_EQ(given.at("set_point_offset_counts"), ExactFloatLiteral(12.0f));
  EXPECT_THAT(given.at("set_point_description"), HasSubstr("0.01 m/min"));
}

TEST(CodegenScheduleRefusal, AMissAtAGridPointIsRefusedNamingThePointAndTheHeaderIsUntouched) {
  const std::string dir = ScheduleFirmwareDir();
  const std::string design = ScheduleFixtureWith([](nlohmann::ordered_json& d) {
    d["schedule"]["points"][1]["meets_spec"] = false;
    d["schedule"]["points"][1]["message"] = "the arc settles in 3.1 ms, beyond 2 ms";
    d["schedule"]["meets_spec"] = false;
    d["meets_spec"] = false;
  });
  const CodegenSummary summary = ScheduleGenerate(design, dir);
  EXPECT_EQ(summary.status, CodegenStatus::kRefused);
  EXPECT_FALSE(summary.ok());  // exit 3
  EXPECT_THAT(summary.message, HasSubstr("$.schedule.points[1] at 7 m/min"));
  EXPECT_THAT(summary.message, HasSubstr("the arc settles in 3.1 ms"));
  EXPECT_EQ(ReadFile(dir + "/generated/gain_table.hpp"), kScheduleSentinelHeader);
  // --allow-miss writes it, as for an unscheduled design.
  EXPECT_TRUE(ScheduleGenerate(design, dir, true).ok());
  EXPECT_THAT(ReadFile(dir + "/generated/gain_table.hpp"),
              HasSubstr("kDesignMeetsSpec = false"));
}

TEST(CodegenScheduleRefusal, AMissBetweenPointsOrAlongTheRampIsNamed) {
  const std::string dir = ScheduleFirmwareDir();
  const CodegenSummary between = ScheduleGenerate(
      ScheduleFixtureWith([](nlohmann::ordered_json& d) {
        d["schedule"]["between"][1]["arc"]["meets_spec"] = false;
        d["schedule"]["between"][1]["meets_spec"] = false;
        d["schedule"]["meets_spec"] = false;
      }),
      dir);
  EXPECT_EQ(between.status, CodegenStatus::kRefused);
  EXPECT_THAT(between.message, HasSubstr("$.schedule.between[1] at 8.5 m/min (between 7 m/min and "
                                         "10 m/min): the arc misses"));
  const CodegenSummary ramp = ScheduleGenerate(
      ScheduleFixtureWith([](nlohmann::ordered_json& d) {
        d["schedule"]["ramp"]["meets_spec"] = false;
        d["schedule"]["meets_spec"] = false;
      }),
      dir);
  EXPECT_EQ(ramp.status, CodegenStatus::kRefused);
  EXPECT_THAT(ramp.message, HasSubstr("$.schedule.ramp (from 4 m/min to 10 m/min)"));
  EXPECT_EQ(ReadFile(dir + "/generated/gain_table.hpp"), kScheduleSentinelHeader);
}

TEST(CodegenScheduleRefusal, APointsControllerThatIsNotWhatItsGainsMakeIsAnInputError) {
  const std::string error = ScheduleErrorReading(ScheduleFixtureWith([](nlohmann::ordered_json& d) {
    d["schedule"]["points"][2]["controller"]["arc"]["Kp"] = 2.5;
  }));
  EXPECT_THAT(error, HasSubstr("$.schedule.points[2].controller"));
  EXPECT_THAT(error, HasSubstr("arc.Kp"));
  EXPECT_THAT(error, HasSubstr("not the one that was verified"));
  // Gains edited without their controller: the same.
  EXPECT_THAT(ScheduleErrorReading(ScheduleFixtureWith([](nlohmann::ordered_json& d) {
                d["schedule"]["points"][0]["short_circuit"]["gains"]["Kp"] = 9.0;
              })),
              HasSubstr("$.schedule.points[0].controller"));
}

TEST(CodegenScheduleRefusal, APointsControllerThatDiffersOutsideTheScheduledFieldsIsAnInputError) {
  // The top-level controller at other E_W limits than every point's.
  const std::string path = ScheduleFixtureWith([](nlohmann::ordered_json& d) {
    d["controller"]["e_w_limits_V"][1] = 80.0;
  });
  const std::string error = ScheduleErrorReading(path);
  EXPECT_THAT(error, HasSubstr("$.schedule.points[0].controller"));
  EXPECT_THAT(error, HasSubstr("outside the scheduled fields"));
  EXPECT_THROW(ScheduleGenerate(path, ScheduleFirmwareDir()), InputError);  // exit 2
}

TEST(CodegenScheduleRefusal, AGridTheFirmwareCannotRunIsAnInputError) {
  EXPECT_THAT(ScheduleErrorReading(ScheduleFixtureWith([](nlohmann::ordered_json& d) {
                d["schedule"]["grid"] = {4, 7, 11};
              })),
              HasSubstr("$.schedule.grid"));
  EXPECT_THAT(ScheduleErrorReading(ScheduleFixtureWith([](nlohmann::ordered_json& d) {
                std::swap(d["schedule"]["points"][0], d["schedule"]["points"][2]);
                d.at("schedule").erase("grid");
              })),
              HasSubstr("$.schedule.points[1].set_point"));
  EXPECT_THAT(ScheduleErrorReading(ScheduleFixtureWith([](nlohmann::ordered_json& d) {
                d["schedule"]["points"][1]["set_point"] = 7.1;
                d.at("schedule").erase("grid");
              })),
              HasSubstr("exactly a float"));
  EXPECT_THAT(ScheduleErrorReading(ScheduleFixtureWith([](nlohmann::ordered_json& d) {
                d["schedule"]["points"] = nlohmann::ordered_json::array();
                d.at("schedule").erase("grid");
              })),
              HasSubstr("$.schedule.points"));
  EXPECT_THAT(ScheduleErrorReading(ScheduleFixtureWith([](nlohmann::ordered_json& d) {
                d["schedule"]["gains"] = 1;
              })),
              HasSubstr("$.schedule.gains"));
  EXPECT_THAT(ScheduleErrorReading(ScheduleFixture()), Not(HasSubstr("$")));
}

}  // namespace
}  // namespace gmaw
