// gmaw-ident's command line without a process: each option lands in the
// identification's options, and the known values are read strictly.

#include "gmaw_ident_cli.h"

#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/parse_tool_options.h"

namespace gmaw {
namespace {

const std::string kIdentCliLog = std::string(GMAW_SOURCE_DIR) + "/data/openloop-paper.csv";

IdentToolOptions ParseIdent(std::vector<std::string> args) {
  return testing::ParseToolOptions<IdentToolOptions>("gmaw-ident", AddIdentOptions, std::move(args));
}

TEST(GmawIdentCli, WithOnlyTheRequiredOptionsTheFitIsThePapersCriterion) {
  const IdentToolOptions options =
      ParseIdent({kIdentCliLog, "--known", "L_H=1.8e-4,RL_ohm=0.016", "-o", "m.json"});
  const IdentificationOptions defaults;
  EXPECT_EQ(options.log_paths, std::vector<std::string>{kIdentCliLog});
  EXPECT_EQ(options.known, "L_H=1.8e-4,RL_ohm=0.016");
  EXPECT_EQ(options.output_path, "m.json");
  EXPECT_EQ(options.identification.outputs, FitOutputs::kCurrent);
  EXPECT_EQ(options.identification.loss, ResidualLoss::kSquared);
  EXPECT_EQ(options.identification.initial_current, InitialCurrent::kEstimated);
  EXPECT_FALSE(options.identification.global_search);
  EXPECT_EQ(options.identification.segmentation.threshold_V, defaults.segmentation.threshold_V);
  EXPECT_FALSE(options.quiet);
  EXPECT_TRUE(options.report_path.empty());
}

TEST(GmawIdentCli, SetPointIsRepeatableAndKeptAsGiven) {
  const IdentToolOptions options =
      ParseIdent({kIdentCliLog, "--known", "L_H=1.8e-4,RL_ohm=0.016", "-o", "m.json",
                  "--set-point", "6.5 m/min", "--set-point", "a.csv=4 m/min"});
  EXPECT_EQ(options.set_points, (std::vector<std::string>{"6.5 m/min", "a.csv=4 m/min"}));
  EXPECT_TRUE(ParseIdent({kIdentCliLog, "--known", "L_H=1.8e-4,RL_ohm=0.016", "-o", "m.json"})
                  .set_points.empty());
}

TEST(GmawIdentCli, TheIssuesCommandLineSetsEveryChoice) {
  const IdentToolOptions options =
      ParseIdent({kIdentCliLog, kIdentCliLog, "--known", "L_H=2e-4,RL_ohm=0.02", "-o", "m.json", "--validate", kIdentCliLog,
             "--report", "r.html", "--global", "--loss", "huber", "--fit", "current+voltage",
             "--initial-current", "measured", "--quiet", "--threshold-V", "12.5",
             "--columns", "time=Time [s],ew=E,iw=I,uarc=U", "--units", "time=ms,iw=kA",
             "--max-iterations", "7"});
  EXPECT_EQ(options.log_paths.size(), 2u);
  EXPECT_EQ(options.validate_paths, std::vector<std::string>{kIdentCliLog});
  EXPECT_EQ(options.report_path, "r.html");
  EXPECT_TRUE(options.identification.global_search);
  EXPECT_EQ(options.identification.loss, ResidualLoss::kHuber);
  EXPECT_EQ(options.identification.outputs, FitOutputs::kCurrentAndVoltage);
  EXPECT_EQ(options.identification.initial_current, InitialCurrent::kMeasured);
  EXPECT_TRUE(options.quiet);
  EXPECT_EQ(options.identification.segmentation.threshold_V, 12.5);
  EXPECT_EQ(options.columns, "time=Time [s],ew=E,iw=I,uarc=U");
  EXPECT_EQ(options.units, "time=ms,iw=kA");
  EXPECT_EQ(options.identification.max_iterations, 7);
}

TEST(GmawIdentCli, ALossOrCriterionItDoesNotKnowIsBadUsage) {
  EXPECT_THROW(ParseIdent({kIdentCliLog, "--known", "L_H=1,RL_ohm=1", "-o", "m.json", "--loss", "cauchy"}),
               CLI::ValidationError);
  EXPECT_THROW(ParseIdent({kIdentCliLog, "--known", "L_H=1,RL_ohm=1", "-o", "m.json", "--fit", "voltage"}),
               CLI::ValidationError);
  EXPECT_THROW(ParseIdent({kIdentCliLog, "-o", "m.json"}), CLI::RequiredError) << "--known is required";
  EXPECT_THROW(ParseIdent({"no-such-log.csv", "--known", "L_H=1,RL_ohm=1", "-o", "m.json"}),
               CLI::ValidationError);
}

TEST(GmawIdentCli, KnownValuesAreReadInSiUnits) {
  const SourceParameters known = ParseKnownValues("RL_ohm=0.016,L_H=1.8e-4");
  EXPECT_EQ(known.L_H, 1.8e-4);
  EXPECT_EQ(known.RL_ohm, 0.016);
}

TEST(GmawIdentCli, MissingOrNonPhysicalKnownValuesAreRefusedNamingTheKey) {
  using ::testing::HasSubstr;
  const auto message = [](const char* text) {
    try {
      ParseKnownValues(text);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(message("L_H=1.8e-4"), HasSubstr("RL_ohm is missing"));
  EXPECT_THAT(message("RL_ohm=0.016"), HasSubstr("L_H is missing"));
  EXPECT_THAT(message("L_H=1.8e-4,RL_ohm=-0.016"), HasSubstr("must be finite and positive"));
  EXPECT_THAT(message("L_H=0,RL_ohm=0.016"), HasSubstr("L_H"));
  EXPECT_THAT(message("L_H=inf,RL_ohm=0.016"), HasSubstr("must be finite and positive"));
  EXPECT_THAT(message("L_H=180uH,RL_ohm=0.016"), HasSubstr("not a number"));
  EXPECT_THAT(message("L_H=1e300,RL_ohm=0.016"),
              HasSubstr("L_H = 1e300 is outside the accepted range [1e-06, 1] H"));
  EXPECT_THAT(message("L_H=1.8e-4,RL_ohm=100"),
              HasSubstr("RL_ohm = 100 is outside the accepted range [1e-06, 10] ohm"));
  EXPECT_THAT(message("L_H=1.8e-4,RL_ohm=0.016,C_F=2"), HasSubstr("unknown key 'C_F'"));
  EXPECT_THAT(message("L_H=1.8e-4,L_H=2e-4,RL_ohm=0.016"), HasSubstr("given twice"));
  EXPECT_THAT(message("L_H"), HasSubstr("is not KEY=VALUE"));
}

}  // namespace
}  // namespace gmaw
