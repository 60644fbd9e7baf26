// gmaw-design's command line, parsed without starting a process.

#include "gmaw_design_cli.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "testing/parse_tool_options.h"
#include "testing/data_dir.h"

namespace gmaw {
namespace {

using testing::kData;
const std::string kDesignModel = kData + "model-paper.json";
const std::string kSpec = kData + "spec-paper.json";
const std::string kGains = kData + "gains-paper-5pct.json";

DesignToolOptions ParseDesign(std::vector<std::string> args) {
  return testing::ParseToolOptions<DesignToolOptions>("gmaw-design", AddDesignOptions, std::move(args));
}

TEST(GmawDesignCli, ReadsADesignsInputsAndOutputs) {
  const DesignToolOptions o =
      ParseDesign({"--model", kDesignModel, "--spec", kSpec, "-o", "d.json", "--report", "r.html"});
  EXPECT_EQ(o.command.model_path, kDesignModel);
  EXPECT_EQ(o.command.spec_path, kSpec);
  EXPECT_EQ(o.command.output_path, "d.json");
  EXPECT_EQ(o.command.report_path, "r.html");
  EXPECT_FALSE(o.command.evaluating());
  EXPECT_FALSE(o.allow_miss);
  EXPECT_TRUE(o.command.design.assess_robustness);
}

TEST(GmawDesignCli, ReadsAnEvaluationWithItsJsonVerdict) {
  const DesignToolOptions o = ParseDesign(
      {"--model", kDesignModel, "--spec", kSpec, "--evaluate", kGains, "--json", "--allow-miss"});
  EXPECT_TRUE(o.command.evaluating());
  EXPECT_EQ(o.command.evaluate_path, kGains);
  EXPECT_TRUE(o.command.json);
  EXPECT_TRUE(o.allow_miss);
}

TEST(GmawDesignCli, ReadsAScheduleGrid) {
  const DesignToolOptions o = ParseDesign(
      {"--model", kDesignModel, "--spec", kSpec, "-o", "d.json", "--grid", "4,5.5,7,10"});
  EXPECT_EQ(o.command.grid, (std::vector<double>{4, 5.5, 7, 10}));
  EXPECT_TRUE(ParseDesign({"--model", kDesignModel, "--spec", kSpec, "-o", "d.json"})
                  .command.grid.empty());
}

TEST(GmawDesignCli, SkipsTheMonteCarloWhenAsked) {
  EXPECT_FALSE(ParseDesign({"--model", kDesignModel, "--spec", kSpec, "-o", "d.json", "--no-robustness"})
                   .command.design.assess_robustness);
}

TEST(GmawDesignCli, RefusesMissingInputsAndFilesThatAreNotThere) {
  EXPECT_THROW(ParseDesign({"--model", kDesignModel, "-o", "d.json"}), CLI::RequiredError);
  EXPECT_THROW(ParseDesign({"--model", kDesignModel + ".absent", "--spec", kSpec, "-o", "d.json"}),
               CLI::ValidationError);
}

TEST(GmawDesignCli, RefusesADesignAndAnEvaluationAtOnce) {
  EXPECT_THROW(ParseDesign({"--model", kDesignModel, "--spec", kSpec, "-o", "d.json", "--evaluate", kGains}),
               CLI::ExcludesError);
  EXPECT_THROW(ParseDesign({"--model", kDesignModel, "--spec", kSpec, "-o", "d.json", "--json"}),
               CLI::RequiresError);
}

TEST(GmawDesignCli, RefusesNeitherADesignNorAnEvaluationBeforeReadingAnything) {
  const DesignToolOptions o = ParseDesign({"--model", kDesignModel, "--spec", kSpec});
  EXPECT_THROW(o.command.Validate(), InputError);
}

TEST(GmawDesignCli, MapsAMissToExitThreeUnlessAllowed) {
  DesignCommandResult result;
  result.design.meets_spec = false;
  EXPECT_EQ(DesignExitStatus(result, false), kExitUnusableResult);
  EXPECT_EQ(DesignExitStatus(result, true), kExitOk);
  result.design.meets_spec = true;
  EXPECT_EQ(DesignExitStatus(result, false), kExitOk);
}

}  // namespace
}  // namespace gmaw
