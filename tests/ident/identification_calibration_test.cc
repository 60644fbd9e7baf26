// The reported uncertainty is honest: over 20 independent simulated logs
// the 95 % intervals hold the truth about 19 times for every parameter the
// data determine.

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gmaw/ident/model_identification.h"
#include "testing/ident_simulated_logs.h"

namespace gmaw {
namespace {

constexpr int kCalibrationSeeds = 20;
// The calibration figure. With a true coverage of 95 % the count
// over 20 logs falls below 17 with probability 1.6 % (binomial), so a
// count under 17 says the intervals are too narrow.
constexpr int kMinCovered = 17;

// Counts, per parameter of both phases, the logs whose interval holds the
// truth and those where the parameter counts as well determined (relative
// standard error at most 25 %, not on a bound).
struct Coverage {
  std::vector<std::string> names;
  std::vector<int> covered;
  std::vector<int> well_determined;
};

Coverage Calibrate(const CircuitModel& truth, std::uint64_t first_seed) {
  Coverage coverage;
  for (int seed = 0; seed < kCalibrationSeeds; ++seed) {
    // Half a second at 50 kHz: some 40 short circuits, small enough for
    // 20 fits in well under a second.
    const ProcessSimulation simulation = testing::SimulateLog(
        truth, {.duration_s = 0.5, .rate_Hz = 50e3, .seed = first_seed + static_cast<std::uint64_t>(seed)});
    const std::vector<WeldLog> logs = {simulation.log};
    const ModelIdentification id = IdentifyModel(logs, truth.known, {});
    EXPECT_TRUE(id.IsUsable()) << id.UnusableReason();
    std::size_t k = 0;
    for (const PhaseIdentification* phase : {&id.short_circuit, &id.arc}) {
      const auto values = PhaseParameters(truth, phase->phase);
      for (std::size_t j = 0; j < phase->parameters.size(); ++j, ++k) {
        const ParameterEstimate& e = phase->parameters[j];
        if (seed == 0) {
          coverage.names.push_back(e.name);
          coverage.covered.push_back(0);
          coverage.well_determined.push_back(0);
        }
        coverage.covered[k] += e.ci95_low <= values[j] && values[j] <= e.ci95_high;
        coverage.well_determined[k] += e.relative_std_error <= 0.25 && !e.at_bound;
      }
    }
  }
  return coverage;
}

int Index(const Coverage& coverage, const std::string& name) {
  for (std::size_t k = 0; k < coverage.names.size(); ++k) {
    if (coverage.names[k] == name) return static_cast<int>(k);
  }
  ADD_FAILURE() << "no parameter " << name;
  return 0;
}

TEST(IdentificationCalibration, ThePapersCircuitIntervalsHoldTheTruthAt95PercentForR1RarcAndEac) {
  const Coverage coverage = Calibrate(testing::PaperCircuit(), 100);
  for (const char* name : {"R1_ohm", "R_arc_ohm", "E_ac_V"}) {
    const int k = Index(coverage, name);
    // Half a second holds only some 40 short circuits: now and then (one
    // log of these 20) they fit a fast capacitor with a smaller R1 about
    // as well as the slow one, and R1's interval widens to say so.
    EXPECT_GE(coverage.well_determined[k], kMinCovered) << name;
    EXPECT_GE(coverage.covered[k], kMinCovered) << name;
  }
  // R2 with C = 2 F is not determined by half a second of constant E_W:
  // it is flagged in most logs, and is no part of the calibration claim.
  EXPECT_LT(coverage.well_determined[Index(coverage, "R2_ohm")], kCalibrationSeeds / 2);
}

TEST(IdentificationCalibration, ACircuitWithAFastCapacitorHasEveryIntervalCalibrated) {
  const Coverage coverage = Calibrate(testing::FastCapacitorCircuit(), 200);
  for (std::size_t k = 0; k < coverage.names.size(); ++k) {
    EXPECT_EQ(coverage.well_determined[k], kCalibrationSeeds) << coverage.names[k];
    EXPECT_GE(coverage.covered[k], kMinCovered) << coverage.names[k];
  }
}

}  // namespace
}  // namespace gmaw
