// The diagnosis of what the fitted circuit misses (ident_diagnosis.h): on
// the circuit's own logs it stays silent; on the physical process with one
// effect at a time it names the kind of effect (time in the phase,
// frequency band, delay).

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gmaw/ident/model_identification.h"
#include "gmaw/sim/physical_process.h"
#include "testing/ident_simulated_logs.h"

namespace gmaw {
namespace {

constexpr double kRate_Hz = 100e3;
constexpr double kDuration_s = 1.0;  // about 90 short circuits and arcs
constexpr int kDiagnosisSeeds = 5;
// The brief's figure: the right kind named in at least 4 of 5 seeds.
constexpr int kRequiredDetections = 4;

bool AnyFinding(const PhaseIdentification& phase) {
  const ResidualDiagnosis& d = phase.diagnosis;
  return d.spectrum.low_frequency_misfit || d.spectrum.high_frequency_misfit ||
         d.time_in_phase.drift || d.time_in_phase.growing || d.delay.significant;
}

ModelIdentification IdentifyLog(const WeldLog& log) {
  IdentificationOptions options;
  return IdentifyModel({log}, SourceParameters{}, options);
}

// The physical process with only what makes droplets transfer (the arc
// length's dynamics, the droplet, the random rupture) and one effect.
enum class Effect { kNeck, kArcLength, kInverterLag };
WeldLog PhysicalLog(Effect effect, std::uint64_t seed) {
  PhysicalProcessParameters p;
  PhysicalEffects off;
  off.arc_voltage_length = off.stickout_resistance = off.neck = false;
  off.inverter_lag = off.pwm_delay = off.current_sensor_lag = off.voltage_sensor_lag = false;
  off.gain_error = off.channel_skew = false;
  p.effects = off;
  switch (effect) {
    case Effect::kNeck: p.effects.neck = true; break;
    case Effect::kArcLength:
      p.effects.arc_voltage_length = true;
      p.effects.stickout_resistance = true;
      break;
    case Effect::kInverterLag:
      p.effects.inverter_lag = true;
      p.effects.pwm_delay = true;
      break;
  }
  ProcessSimulationOptions options;
  options.duration_s = kDuration_s;
  options.seed = seed;
  options.acquisition.rate_Hz = kRate_Hz;
  options.excitation.kind = ExcitationKind::kPrbs;  // E_W moves: a delay shows
  return SimulatePhysicalProcess(p, options).log;
}

template <typename Detected>
int CountDetections(Effect effect, const char* name, Detected detected) {
  int count = 0;
  for (int seed = 1; seed <= kDiagnosisSeeds; ++seed) {
    const ModelIdentification id = IdentifyLog(PhysicalLog(effect, static_cast<std::uint64_t>(seed)));
    count += detected(id) ? 1 : 0;
  }
  std::cout << name << ": named in " << count << " of " << kDiagnosisSeeds << " seeds\n";
  return count;
}

bool Warns(const PhaseIdentification& phase, const std::string& words) {
  return std::any_of(phase.warnings.begin(), phase.warnings.end(),
                     [&](const std::string& w) { return w.find(words) != std::string::npos; });
}

TEST(IdentificationDiagnosis, StaysSilentOnTheCircuitsOwnLogs) {
  int alarms = 0;
  for (int seed = 1; seed <= kDiagnosisSeeds; ++seed) {
    testing::SimulatedLogOptions options{.duration_s = kDuration_s, .rate_Hz = kRate_Hz,
                                         .seed = static_cast<std::uint64_t>(40 + seed)};
    // PRBS and constant E_W, on the paper's circuit and one that is not.
    options.excitation = seed % 2 ? ExcitationKind::kPrbs : ExcitationKind::kConstant;
    const CircuitModel truth = seed <= 3 ? testing::PaperCircuit() : testing::FastCapacitorCircuit();
    const ModelIdentification id = IdentifyLog(testing::SimulateLog(truth, options).log);
    alarms += AnyFinding(id.short_circuit) + AnyFinding(id.arc);
  }
  EXPECT_EQ(alarms, 0);
}

TEST(IdentificationDiagnosis, SaysTheMisfitChangesAlongTheShortCircuitWhenTheBridgeNecks) {
  const int count = CountDetections(Effect::kNeck, "neck", [](const ModelIdentification& id) {
    const ResidualTimeInPhase& t = id.short_circuit.diagnosis.time_in_phase;
    // Either sentence: the misfit growing towards the end, or a drift read
    // as the bridge changing.
    return (t.growing && Warns(id.short_circuit, "towards the end of the short circuit")) ||
           (t.drift && Warns(id.short_circuit, "(a neck?)"));
  });
  EXPECT_GE(count, kRequiredDetections);
}

TEST(IdentificationDiagnosis, PutsTheArcsMisfitAtLowFrequencyWhenTheArcLengthMoves) {
  const int count = CountDetections(Effect::kArcLength, "arc length", [](const ModelIdentification& id) {
    return id.arc.diagnosis.spectrum.low_frequency_misfit && Warns(id.arc, "at low frequency");
  });
  EXPECT_GE(count, kRequiredDetections);
}

TEST(IdentificationDiagnosis, FindsTheCurrentFollowingEwLateBehindAnInverterLag) {
  const int count = CountDetections(Effect::kInverterLag, "inverter lag", [](const ModelIdentification& id) {
    const ResidualDelay& sc = id.short_circuit.diagnosis.delay;
    const ResidualDelay& arc = id.arc.diagnosis.delay;
    // The delay's own sentence ("late" alone is also in "correlated").
    return (sc.significant || arc.significant) &&
           (Warns(id.arc, "the current follows E_W") ||
            Warns(id.short_circuit, "the current follows E_W"));
  });
  EXPECT_GE(count, kRequiredDetections);
}

}  // namespace
}  // namespace gmaw
