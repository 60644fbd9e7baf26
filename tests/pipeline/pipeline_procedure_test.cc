// The main job on the sample procedure: data/procedure-{4,7,10}.csv, three
// open-loop logs at three wire-feed speeds simulated from
// data/procedure-family.json (the fixture pipeline_procedure_run,
// tests/run_pipeline_sample.sh with the three logs). What it must give: a model per
// operating point and the family between them, a gain schedule that meets
// the spec at every grid point, between them and along a wire-feed ramp,
// and a firmware built with it.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "gmaw/codegen/gain_table_codegen.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/json_file.h"
#include "gmaw/model/operating_points.h"
#include "testing/data_dir.h"

#ifdef GMAW_PIPELINE_PROCEDURE_DIR
namespace gmaw {
namespace {

namespace fs = std::filesystem;
using testing::kData;

const fs::path kProcedure = GMAW_PIPELINE_PROCEDURE_DIR;
const fs::path kProcedureOut = kProcedure / "out";

// Each point's arc parameters against the truth it was simulated from: the
// identification's own tests hold 2 % on purpose-made logs, and these are
// 0.5 s logs with 2 A of noise (about 35 arcs each); 3 % guards the
// pipeline's wiring without asking more of half a second than it holds.
constexpr double kPointTolerance = 0.03;
// The family's prediction at a set-point between the logged ones, against
// the family the logs came from: the figure asked for E_ac and R_arc.
constexpr double kHeldOutTolerance = 0.02;
// dI/dt along the wire-feed ramp, the figure asked for.
constexpr double kRampDidtTolerance = 0.02;

ModelFamily ProcedureFamily() {
  const std::optional<ModelFamily> family = ReadModelFamily((kProcedureOut / "model.json").string());
  EXPECT_TRUE(family.has_value()) << "model.json has no operating_points";
  return family.value_or(ModelFamily{});
}

TEST(PipelineOnTheSampleProcedure, IdentifiesEachOperatingPointNearItsTruth) {
  const ModelFamily family = ProcedureFamily();
  ASSERT_EQ(family.points.size(), 3u);
  const double set_points[] = {4, 7, 10};
  for (std::size_t k = 0; k < 3; ++k) {
    const OperatingPoint& point = family.points[k];
    EXPECT_EQ(point.set_point, set_points[k]);
    const std::string stem = "procedure-" + std::to_string(static_cast<int>(set_points[k]));
    const JsonDocument truth = JsonDocument::Load(kData + stem + ".truth.json");
    const JsonNode arc = truth.root().At("model").At("arc").At("parameters");
    const double R_arc_ohm = arc.At("R_arc_ohm").Number();
    const double E_ac_V = arc.At("E_ac_V").Number();
    EXPECT_NEAR(point.model.arc.R_arc_ohm, R_arc_ohm, kPointTolerance * R_arc_ohm) << stem;
    EXPECT_NEAR(point.model.arc.E_ac_V, E_ac_V, kPointTolerance * E_ac_V) << stem;
  }
}

TEST(PipelineOnTheSampleProcedure, PredictsTheArcBetweenTheLoggedSetPoints) {
  const ModelFamily family = ProcedureFamily();
  const std::optional<ModelFamily> truth = ReadModelFamily(kData + "procedure-family.json");
  ASSERT_TRUE(truth.has_value());
  for (const double set_point : {5.5, 8.5}) {
    const CircuitModel predicted = family.At(set_point);
    const CircuitModel expected = truth->At(set_point);
    EXPECT_NEAR(predicted.arc.E_ac_V, expected.arc.E_ac_V,
                kHeldOutTolerance * expected.arc.E_ac_V) << set_point;
    EXPECT_NEAR(predicted.arc.R_arc_ohm, expected.arc.R_arc_ohm,
                kHeldOutTolerance * expected.arc.R_arc_ohm) << set_point;
  }
}

TEST(PipelineOnTheSampleProcedure, SchedulesGainsThatMeetTheSpecAtBetweenAndAlongTheRamp) {
  const JsonDocument design = JsonDocument::Load((kProcedureOut / "design.json").string());
  const JsonNode schedule = design.root().At("schedule");
  EXPECT_TRUE(design.root().At("meets_spec").Boolean());
  EXPECT_TRUE(schedule.At("meets_spec").Boolean()) << schedule.At("message").String();
  EXPECT_EQ(schedule.At("unit").String(), "m/min");
  const nlohmann::ordered_json& json = schedule.json();
  ASSERT_EQ(json.at("grid").size(), 3u);
  ASSERT_EQ(json.at("points").size(), 3u);
  for (const auto& point : json.at("points")) EXPECT_TRUE(point.at("meets_spec").get<bool>());
  // Three checks between each pair of neighbours.
  ASSERT_EQ(json.at("between").size(), 6u);
  for (const auto& check : json.at("between")) {
    EXPECT_TRUE(check.at("meets_spec").get<bool>()) << check.at("set_point");
  }
  const auto& ramp = json.at("ramp");
  EXPECT_TRUE(ramp.at("meets_spec").get<bool>());
  EXPECT_EQ(ramp.at("from").get<double>(), 4.0);
  EXPECT_EQ(ramp.at("to").get<double>(), 10.0);
  EXPECT_GT(ramp.at("gain_changes").get<int>(), 0);
  for (const char* phase : {"short_circuit", "arc"}) {
    EXPECT_LE(std::abs(ramp.at("didt_error_max").at(phase).get<double>()), kRampDidtTolerance)
        << phase;
  }
}

TEST(PipelineOnTheSampleProcedure, BuildsTheScheduledTableIntoTheFirmware) {
  const std::string header = ReadFile((kProcedureOut / "gain_table.hpp").string());
  EXPECT_NE(header.find("inline constexpr bool kScheduled = true;"), std::string::npos);
  EXPECT_NE(header.find("inline constexpr std::uint32_t kScheduleSize = 3;"), std::string::npos);
  EXPECT_EQ(ReadFile(GainTableHeaderPath((kProcedure / "firmware").string())), header);
  EXPECT_GT(fs::file_size(kProcedureOut / "gmaw_fw.elf"), 0u);
}

TEST(PipelineOnTheSampleProcedure, ReportsTheParametersAndTheGainsAgainstTheSetPoint) {
  const std::string report = ReadFile((kProcedureOut / "report.html").string());
  for (const char* name : {"R_arc_ohm against the set-point", "E_ac_V against the set-point",
                           "short circuit: Kp, Ti and Td against the set-point",
                           "arc: Kp, Ti and Td against the set-point",
                           "in each window of the ramp"}) {
    EXPECT_NE(report.find(name), std::string::npos) << name;
  }
}

}  // namespace
}  // namespace gmaw
#endif  // GMAW_PIPELINE_PROCEDURE_DIR
