// The verdict on a converged fit: a fit of the process's own circuit is
// usable, and each fault a user's log or command line can carry (L in mH
// typed as H, an inverted channel, swapped channels, time in ms read as s,
// a wrong phase threshold, logs at different set-points fitted as one) is
// refused with its likely cause named. Each fault is injected into a log
// gmaw-sim's process simulator wrote.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/json_file.h"
#include "gmaw/ident/identification_run.h"
#include "gmaw/ident/model_identification.h"
#include "testing/ident_simulated_logs.h"
#include "testing/scratch_dir.h"

namespace gmaw {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

WeldLog Log(std::uint64_t seed = 51, const CircuitModel& model = testing::FastCapacitorCircuit()) {
  return testing::SimulateLog(model, {.duration_s = 0.3, .seed = seed}).log;
}

ModelIdentification FitLogs(const std::vector<WeldLog>& logs, SourceParameters known = {},
                             const IdentificationOptions& options = {}) {
  return IdentifyModel(logs, known, options);
}

std::string Causes(const ModelIdentification& id) {
  std::string all;
  for (const std::string& cause : id.verdict.causes) all += cause + "\n";
  return all;
}

std::string Warnings(const ModelIdentification& id) {
  std::string all;
  for (const PhaseIdentification* p : {&id.short_circuit, &id.arc}) {
    for (const std::string& w : p->warnings) all += w + "\n";
  }
  return all;
}

TEST(FitVerdict, AFitOfTheProcesssOwnCircuitIsUsableAndItsNoiseFloorIsTheTransducers) {
  const ProcessSimulation simulated =
      testing::SimulateLog(testing::FastCapacitorCircuit(), {.duration_s = 0.3, .seed = 51});
  const ModelIdentification id = FitLogs({simulated.log});
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  EXPECT_TRUE(id.verdict.usable) << id.verdict.Text();
  // The second differences see the transducer's noise and the ADC's
  // rounding; within 20 % (the median of some 10^4 squares, and the
  // rounding is not Gaussian).
  const double noise_sd = std::sqrt(testing::CurrentNoiseVariance_A2(simulated.truth.options));
  EXPECT_NEAR(id.verdict.noise_sd_current_arc_A, noise_sd, 0.2 * noise_sd);
  // L from the source's equation alone: within 5 % of the known 180 uH.
  EXPECT_NEAR(id.verdict.L_from_logs_H, SourceParameters{}.L_H, 0.05 * SourceParameters{}.L_H);
}

TEST(FitVerdict, LInMillihenriesTypedAsHenriesIsRefusedAndNamed) {
  SourceParameters known;
  known.L_H *= 1e3;
  const ModelIdentification id = FitLogs({Log()}, known);
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  EXPECT_FALSE(id.verdict.usable);
  EXPECT_THAT(Causes(id), HasSubstr("L in mH typed as H"));
}

TEST(FitVerdict, AnInvertedCurrentIsRefusedNamedAndItsResidualCorrelationStaysACorrelation) {
  WeldLog log = Log();
  log.i_w_A.Apply([](double i) { return -i; });
  const ModelIdentification id = FitLogs({log});
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  EXPECT_FALSE(id.verdict.usable);
  EXPECT_THAT(Causes(id), HasSubstr("current channel looks inverted"));
  EXPECT_THAT(Warnings(id), Not(HasSubstr("the model is usable")));
  for (const PhaseIdentification* p : {&id.short_circuit, &id.arc}) {
    for (const double r : p->residuals.autocorrelation) EXPECT_LE(std::abs(r), 1.0);
  }
}

TEST(FitVerdict, AnInvertedSourceVoltageIsRefusedAndNamed) {
  WeldLog log = Log();
  log.e_w_V.Apply([](double e) { return -e; });
  const ModelIdentification id = FitLogs({log});
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  EXPECT_FALSE(id.verdict.usable);
  EXPECT_THAT(Causes(id), HasSubstr("E_W looks inverted"));
}

TEST(FitVerdict, SwappedOrInvertedVoltageChannelsAreNamedBeforeAnyFit) {
  WeldLog swapped = Log();
  std::swap(swapped.e_w_V, swapped.u_arc_V);
  try {
    FitLogs({swapped});
    ADD_FAILURE() << "a log with E_W and u_arc swapped was identified";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("are E_W and u_arc swapped"));
  }
  WeldLog crossed = Log();
  std::swap(crossed.i_w_A, crossed.u_arc_V);
  try {
    FitLogs({crossed});
    ADD_FAILURE() << "a log with the current and u_arc swapped was identified";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("are the current and u_arc swapped"));
  }
  WeldLog inverted = Log();
  inverted.u_arc_V.Apply([](double u) { return -u; });
  try {
    FitLogs({inverted});
    ADD_FAILURE() << "a log with an inverted joint voltage was identified";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("joint-voltage channel looks inverted"));
  }
}

TEST(FitVerdict, TimeInMillisecondsReadAsSecondsIsRefusedAndNamed) {
  WeldLog log = Log();
  log.time_s.Apply([](double t) { return t * 1e3; });
  log.sample_time_s *= 1e3;
  log.rate_Hz /= 1e3;
  const ModelIdentification id = FitLogs({log});
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  EXPECT_FALSE(id.verdict.usable);
  EXPECT_THAT(Causes(id), HasSubstr("time looks read in s where the log has ms"));
}

TEST(FitVerdict, AThresholdInsideTheArcsVoltageBandIsRefusedAndNamed) {
  IdentificationOptions options;
  options.segmentation.threshold_V = 24;  // the arcs run at 14 V + 50 mOhm x 100-300 A
  const ModelIdentification id = FitLogs({Log()}, {}, options);
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  EXPECT_FALSE(id.verdict.usable);
  EXPECT_THAT(Causes(id), HasSubstr("the phase threshold 24 V lies inside a band"));
}

TEST(FitVerdict, AValueAtItsBoundIsNotFollowedByTheExperimentThatWouldSettleIt) {
  SourceParameters known;
  known.L_H *= 1e3;
  const ModelIdentification id = FitLogs({Log()}, known);
  for (const PhaseIdentification* p : {&id.short_circuit, &id.arc}) {
    for (const std::string& w : p->warnings) {
      if (w.find("edge of its physical range") == std::string::npos) continue;
      EXPECT_THAT(w, AllOf(Not(HasSubstr("would settle it")), Not(HasSubstr("would determine"))));
    }
  }
}

TEST(FitVerdict, AKnownSourceResistanceFarFromTheLogsIsRefusedAndNamed) {
  SourceParameters known;
  known.RL_ohm = 0.2;  // the truth is 16 mOhm
  const ModelIdentification id = FitLogs({Log()}, known);
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  EXPECT_FALSE(id.verdict.usable);
  EXPECT_THAT(Causes(id), HasSubstr("the known RL_ohm = 0.2 ohm differs"));
  // R_L from the logs alone: within 2 mOhm of the simulator's 16 mOhm.
  EXPECT_NEAR(id.verdict.RL_from_logs_ohm, SourceParameters{}.RL_ohm, 2e-3);
}

TEST(FitVerdict, AWellDeterminedParameterHeldAtItsBoundMakesTheFitUnusable) {
  const std::vector<WeldLog> logs = {Log()};
  ModelIdentification id = FitLogs(logs);
  ASSERT_TRUE(JudgeIdentification(logs, id, {}).usable);
  ParameterEstimate& E_ac = id.arc.parameters[1];
  E_ac.at_bound = true;
  EXPECT_THAT(JudgeIdentification(logs, id, {}).Text(),
              HasSubstr("arc: E_ac_V ran to the bound of its physical range"));
  // Poorly determined at its bound, it is a warning about the experiment,
  // not a verdict.
  E_ac.relative_std_error = 2 * IdentificationOptions{}.max_relative_std_error;
  EXPECT_TRUE(JudgeIdentification(logs, id, {}).usable);
}

CircuitModel WithArcVoltage(double E_ac_V) {
  CircuitModel model = testing::PaperCircuit();
  model.arc.E_ac_V = E_ac_V;
  return model;
}

TEST(FitVerdict, LogsAtThreeSetPointsFittedAsOneAreRefusedNamingThoseThatDisagree) {
  std::vector<WeldLog> logs = {Log(61, WithArcVoltage(8)), Log(62, WithArcVoltage(11)),
                               Log(63, WithArcVoltage(14))};
  logs[0].path = "wire-feed-4.csv";
  logs[1].path = "wire-feed-6.csv";
  logs[2].path = "wire-feed-8.csv";
  const ModelIdentification id = FitLogs(logs);
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  ASSERT_EQ(id.agreement.size(), 3u);
  EXPECT_FALSE(id.verdict.usable);
  EXPECT_THAT(id.verdict.Text(), AllOf(HasSubstr("the logs do not share one model"),
                                       HasSubstr("wire-feed-4.csv (arc MSE"),
                                       HasSubstr("wire-feed-8.csv (arc MSE"),
                                       HasSubstr("one model per set-point")));
  EXPECT_FALSE(id.agreement[0].arc.agrees);
  EXPECT_FALSE(id.agreement[2].arc.agrees);
}

TEST(FitVerdict, LogsOfOneCircuitAtTwoSourceVoltagesAgree) {
  const CircuitModel truth = testing::PaperCircuit();
  ProcessSimulationOptions low, high;
  low.duration_s = high.duration_s = 0.3;
  low.seed = 35;
  high.seed = 36;
  high.excitation.e_w_V = 26.0;
  const ModelIdentification id =
      FitLogs({SimulateProcess(truth, low).log, SimulateProcess(truth, high).log});
  ASSERT_EQ(id.agreement.size(), 2u);
  EXPECT_TRUE(id.verdict.usable) << id.verdict.Text();
  for (const LogAgreement& a : id.agreement) EXPECT_TRUE(a.fitted_alone && a.agrees()) << a.path;
}

class FitVerdictRun : public gmaw::testing::ScratchDirTest {
 protected:
  FitVerdictRun() : ScratchDirTest("gmaw-fit-verdict") {}
};

TEST_F(FitVerdictRun, AnUnusableFitWritesNoModelUnlessAcceptedAndThenRecordsItsVerdict) {
  WeldLog log = Log();
  log.i_w_A.Apply([](double i) { return -i; });
  const std::string log_path = Path("inverted.csv");
  WriteWeldLog(log_path, log);
  IdentificationRequest request;
  request.log_paths = {log_path};
  request.model_path = Path("model.json");
  try {
    RunIdentification(request);
    ADD_FAILURE() << "an unusable fit was written";
  } catch (const UnusableResult& error) {
    EXPECT_THAT(error.what(), AllOf(HasSubstr("must not be used"), HasSubstr("inverted"),
                                    HasSubstr("--accept-poor-fit")));
  }
  EXPECT_FALSE(std::filesystem::exists(request.model_path));
  request.accept_poor_fit = true;
  RunIdentification(request);
  const nlohmann::json model = nlohmann::json::parse(ReadFile(request.model_path));
  EXPECT_FALSE(model["verdict"]["usable"].get<bool>());
  EXPECT_TRUE(model["verdict"]["accepted"].get<bool>());
  EXPECT_FALSE(model["verdict"]["causes"].empty());
}

}  // namespace
}  // namespace gmaw
