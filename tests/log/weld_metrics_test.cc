// The paper's performance measures on piecewise-ramp logs whose answers
// are known exactly: slopes, durations, peaks and RMS values follow from
// the signal's definition, sample by sample.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <string>
#include <vector>

#include "gmaw/core/errors.h"
#include "gmaw/core/json_file.h"
#include "gmaw/log/weld_metrics.h"
#include "testing/synthetic_weld_log.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

constexpr double kDt_s = 20e-6;  // 50 kHz
// Least squares and means over exact samples, as the log keeps them: each
// rounded to float32 (2^-24 of itself), relative to the value (or to 1
// near zero); the sums of doubles add far less.
constexpr double kRelativeRoundoff = 0x1p-23;

void ExpectClose(double actual, double expected) {
  EXPECT_NEAR(actual, expected, kRelativeRoundoff * std::max(1.0, std::abs(expected)));
}

// A periodic controlled waveform, sample-aligned: each short circuit of
// sc_samples ramps up from floor_A at sc_slope; each arc starts at the
// peak and ramps down at arc_slope to floor_A, where it is held. Arc
// lengths alternate between the two given. u_arc = 2 V in the short
// circuit and E_ac + R_arc i in the arc.
struct RampLog {
  std::size_t sc_samples = 125;                  // 2.5 ms
  std::size_t arc_samples[2] = {500, 700};       // 10 ms and 14 ms
  double sc_slope_A_per_s = 55e3;
  double arc_slope_A_per_s = -22e3;
  double floor_A = 137;
  std::size_t sc_hold_samples = 0;  // a flat top after the ramp, inside the short circuit
  int cycles = 8;

  double ArcCurrent(double peak_A, std::size_t k) const {
    return std::max(floor_A, peak_A + arc_slope_A_per_s * static_cast<double>(k) * kDt_s);
  }
  double ScCurrent(std::size_t k) const {
    const std::size_t ramp = std::min(k, sc_samples - sc_hold_samples);
    return floor_A + sc_slope_A_per_s * static_cast<double>(ramp) * kDt_s;
  }
  double Peak_A() const {
    return floor_A + sc_slope_A_per_s * static_cast<double>(sc_samples - sc_hold_samples) * kDt_s;
  }
  static double ArcVoltage(double i) { return 11.0 + 0.088 * i; }

  // The log, and its complete phases: it begins and ends with part of an
  // arc at the floor (100 samples each).
  WeldLog Make(std::vector<PhaseSegment>* phases) const {
    WeldLog log;
    log.path = "ramps.csv";
    const auto add = [&](double i, double u) {
      log.time_s.push_back(static_cast<double>(log.time_s.size()) * kDt_s);
      log.i_w_A.push_back(i);
      log.u_arc_V.push_back(u);
    };
    const auto mark = [&](Phase phase, std::size_t begin) {
      PhaseSegment segment;
      segment.phase = phase;
      segment.begin = begin;
      segment.end = log.size();
      segment.start_s = log.time_s[begin];
      segment.end_s = static_cast<double>(segment.end) * kDt_s;
      phases->push_back(segment);
    };
    for (int k = 0; k < 100; ++k) add(floor_A, ArcVoltage(floor_A));
    for (int c = 0; c < cycles; ++c) {
      std::size_t begin = log.size();
      for (std::size_t k = 0; k < sc_samples; ++k) add(ScCurrent(k), 2.0);
      mark(Phase::kShortCircuit, begin);
      begin = log.size();
      const std::size_t arc = arc_samples[c % 2];
      for (std::size_t k = 0; k < (c + 1 < cycles ? arc : 100); ++k) {
        add(ArcCurrent(Peak_A(), k), ArcVoltage(ArcCurrent(Peak_A(), k)));
      }
      if (c + 1 < cycles) mark(Phase::kArc, begin);
    }
    log.sample_time_s = kDt_s;
    log.rate_Hz = 1.0 / kDt_s;
    return log;
  }
};

TEST(WeldMetrics, TakesTheSlopesOfTheRampsExactly) {
  RampLog ramps;
  std::vector<PhaseSegment> phases;
  const WeldLog log = ramps.Make(&phases);
  const WeldMetrics m = ComputeWeldMetrics(log, phases);
  ExpectClose(m.didt_sc_A_per_ms, 55.0);
  ExpectClose(m.didt_arc_A_per_ms, 22.0);
}

TEST(WeldMetrics, LeavesTheHoldAtTheTopOfAShortCircuitOutOfItsSlope) {
  RampLog ramps;
  ramps.sc_hold_samples = 50;  // a 1.5-ms ramp, then 1 ms flat
  std::vector<PhaseSegment> phases;
  const WeldLog log = ramps.Make(&phases);
  const PhaseSegment& sc = phases.front();
  ExpectClose(PhaseRampSlope_A_per_s(log, sc), 55e3);
  ExpectClose(ComputeWeldMetrics(log, phases).didt_sc_A_per_ms, 55.0);
}

TEST(WeldMetrics, MeasuresRmsPeaksDurationsRateAndIvccFromTheCompletePhases) {
  RampLog ramps;
  std::vector<PhaseSegment> phases;
  const WeldLog log = ramps.Make(&phases);
  const WeldMetrics m = ComputeWeldMetrics(log, phases);

  // From the signal's definition, over the complete phases only.
  double i2 = 0, u2 = 0;
  std::size_t n = 0;
  std::vector<double> arc_ms;
  for (int c = 0; c < ramps.cycles; ++c) {
    for (std::size_t k = 0; k < ramps.sc_samples; ++k, ++n) {
      i2 += ramps.ScCurrent(k) * ramps.ScCurrent(k);
      u2 += 4.0;
    }
    if (c + 1 == ramps.cycles) break;
    const std::size_t arc = ramps.arc_samples[c % 2];
    arc_ms.push_back(static_cast<double>(arc) * kDt_s * 1e3);
    for (std::size_t k = 0; k < arc; ++k, ++n) {
      const double i = ramps.ArcCurrent(ramps.Peak_A(), k);
      i2 += i * i;
      u2 += RampLog::ArcVoltage(i) * RampLog::ArcVoltage(i);
    }
  }
  ExpectClose(m.i_rms_A, std::sqrt(i2 / static_cast<double>(n)));
  ExpectClose(m.u_rms_V, std::sqrt(u2 / static_cast<double>(n)));

  // Seven arcs each followed by a short circuit; the peak is the arc's
  // first sample, where the current and the arc voltage are highest.
  EXPECT_EQ(m.cycles, 7u);
  EXPECT_EQ(m.short_circuits, 8u);
  EXPECT_EQ(m.arcs, 7u);
  ExpectClose(m.i_peak_mean_A, ramps.Peak_A());
  ExpectClose(m.u_peak_mean_V, RampLog::ArcVoltage(ramps.Peak_A()));

  // Arcs of 10, 14, 10, 14, 10, 14, 10 ms; short circuits all 2.5 ms.
  double mean = 0;
  for (double a : arc_ms) mean += a / static_cast<double>(arc_ms.size());
  double squares = 0;
  for (double a : arc_ms) squares += (a - mean) * (a - mean);
  const double sd = std::sqrt(squares / static_cast<double>(arc_ms.size() - 1));
  ExpectClose(m.t_arc_mean_ms, mean);
  ExpectClose(m.t_arc_sd_ms, sd);
  ExpectClose(m.t_sc_mean_ms, 2.5);
  ExpectClose(m.t_sc_sd_ms, 0.0);
  ExpectClose(m.ivcc, sd / mean);
  // Cycles of 12.5 and 16.5 ms: four of the first, three of the second.
  ExpectClose(m.sc_rate_per_s, 7.0 / (4 * 12.5e-3 + 3 * 16.5e-3));
}

TEST(WeldMetrics, SegmentsTheRampLogIntoThePhasesItWasBuiltFrom) {
  RampLog ramps;
  std::vector<PhaseSegment> phases;
  const WeldLog log = ramps.Make(&phases);
  const auto found = SegmentPhases(log);
  ASSERT_EQ(found.size(), phases.size());
  for (std::size_t p = 0; p < phases.size(); ++p) {
    EXPECT_EQ(found[p].begin, phases[p].begin);
    EXPECT_EQ(found[p].end, phases[p].end);
  }
  const WeldMetrics m = ComputeWeldMetrics(log);
  ExpectClose(m.didt_sc_A_per_ms, 55.0);
  EXPECT_EQ(m.cycles, 7u);
}

TEST(WeldMetrics, RecoversTheSlopesOfANoisyLogOnAverage) {
  testing::SyntheticWeldOptions options;
  options.seed = 5;
  options.duration_s = 2.0;
  options.current_noise_sd_A = 2.0;
  options.voltage_noise_sd_V = 0.25;
  const auto truth = testing::MakeSyntheticWeldLog(options);
  const WeldMetrics m = ComputeWeldMetrics(truth.log);
  // Per phase, 2 A of noise over ramps of 25 samples and more gives a
  // slope error of a few A/ms; averaged over ~150 phases, under 1 A/ms.
  constexpr double kMeanSlopeNoise_A_per_ms = 1.0;
  EXPECT_NEAR(m.didt_sc_A_per_ms, 55.0, kMeanSlopeNoise_A_per_ms);
  EXPECT_NEAR(m.didt_arc_A_per_ms, 22.0, kMeanSlopeNoise_A_per_ms);
}

TEST(WeldMetrics, GivesNoNumberWhereTheLogHasNoCycle) {
  WeldLog log;
  log.path = "arc-only.csv";
  for (int k = 0; k < 100; ++k) {
    log.time_s.push_back(k * kDt_s);
    log.i_w_A.push_back(150);
    log.u_arc_V.push_back(24);
  }
  const WeldMetrics m = ComputeWeldMetrics(log);
  EXPECT_EQ(m.cycles, 0u);
  EXPECT_TRUE(std::isnan(m.didt_sc_A_per_ms));
  EXPECT_TRUE(std::isnan(m.ivcc));
  const auto json = WeldMetricsToJson(m);
  EXPECT_TRUE(json["didt_sc_A_per_ms"].is_null());
  EXPECT_EQ(json["cycles"], 0);
  EXPECT_THAT(FormatWeldMetricsTable({m}), HasSubstr("-"));
}

TEST(WeldMetrics, WritesTheKeysOfInterfacesMdInTheReport) {
  RampLog ramps;
  std::vector<PhaseSegment> phases;
  const WeldMetrics m = ComputeWeldMetrics(ramps.Make(&phases), phases);
  const auto report = WeldMetricsReportJson({m, m}, SegmentationOptions{});
  EXPECT_EQ(report["schema"], "gmaw-metrics/1");
  EXPECT_EQ(report["threshold_V"], 14.4);
  ASSERT_EQ(report["logs"].size(), 2u);
  for (const char* key :
       {"didt_sc_A_per_ms", "didt_arc_A_per_ms", "i_rms_A", "u_rms_V", "i_peak_mean_A",
        "u_peak_mean_V", "t_arc_mean_ms", "t_arc_sd_ms", "t_sc_mean_ms", "t_sc_sd_ms",
        "sc_rate_per_s", "ivcc", "cycles"}) {
    EXPECT_TRUE(report["logs"][0].contains(key)) << key;
  }
  EXPECT_EQ(report["logs"][0]["didt_sc_A_per_ms"].get<double>(), m.didt_sc_A_per_ms);
}

TEST(WeldMetrics, SetsLogsSideBySideInTheTable) {
  RampLog ramps;
  std::vector<PhaseSegment> phases;
  WeldMetrics a = ComputeWeldMetrics(ramps.Make(&phases), phases);
  WeldMetrics b = a;
  a.path = "C1_S1.csv";
  b.path = "C2_S2.csv";
  b.didt_sc_A_per_ms = 60.6;
  const std::string table = FormatWeldMetricsTable({a, b});
  EXPECT_THAT(table, HasSubstr("C1_S1.csv  C2_S2.csv"));
  EXPECT_THAT(table, HasSubstr("dI/dt short circuit [A/ms]"));
  EXPECT_THAT(table, HasSubstr("55.0       60.6"));
}

TEST(WeldMetrics, RefusesALogWithoutCurrentOrVoltage) {
  WeldLog log;
  log.path = "voltage-only.csv";
  log.time_s = {0, 1};
  log.u_arc_V = {20, 20};
  EXPECT_THROW(ComputeWeldMetrics(log), InputError);
}

// A noisy synthetic weld of about a second, read back through the reader
// so that it carries what the reader flags (gaps, flat tops).
WeldLog ReadBack(const WeldLog& log) { return ParseWeldLog(FormatWeldLog(log), log.path); }

testing::SyntheticWeldLog NoisyWeld(std::uint64_t seed) {
  testing::SyntheticWeldOptions options;
  options.seed = seed;
  options.duration_s = 1.0;
  options.current_noise_sd_A = 2.0;
  options.voltage_noise_sd_V = 0.25;
  auto weld = testing::MakeSyntheticWeldLog(options);
  weld.log.path = "weld.csv";
  return weld;
}

const WeldMetricsWarning* WarningOf(const WeldMetrics& m, const std::string& kind) {
  for (const WeldMetricsWarning& warning : m.warnings) {
    if (warning.kind == kind) return &warning;
  }
  return nullptr;
}

WeldLog ClippedAt(WeldLog log, double full_scale_A) {
  log.i_w_A.Apply([&](double i) { return std::min(i, full_scale_A); });
  return ReadBack(log);
}

TEST(WeldMetrics, SaysSoWhenSomeCyclesPeakAtTheAdcFullScale) {
  const WeldLog clean = NoisyWeld(11).log;
  const WeldMetrics unclipped = ComputeWeldMetrics(ReadBack(clean));
  EXPECT_EQ(WarningOf(unclipped, "current_saturated"), nullptr);
  // Just under the highest peak: the longest short circuits only.
  const double highest_A = *std::max_element(clean.i_w_A.begin(), clean.i_w_A.end());
  const WeldMetrics m = ComputeWeldMetrics(ClippedAt(clean, highest_A - 4.0));
  const WeldMetricsWarning* warning = WarningOf(m, "current_saturated");
  ASSERT_NE(warning, nullptr);
  EXPECT_FALSE(warning->refuses_log);
  EXPECT_GE(m.current_clipped_cycles, 1u);
  EXPECT_LE(static_cast<double>(m.current_clipped_cycles),
            kMaxClippedCycleFraction * static_cast<double>(m.cycles));
  EXPECT_THAT(warning->message, HasSubstr("weld.csv: "));
  EXPECT_THAT(warning->message, HasSubstr("full scale"));
  EXPECT_NO_THROW(RefuseUntrustworthyMeasures(m));
  const auto json = WeldMetricsToJson(m);
  ASSERT_EQ(json["warnings"].size(), 1u);
  EXPECT_EQ(json["warnings"][0]["kind"], "current_saturated");
  EXPECT_EQ(json["warnings"][0]["message"], warning->message);
}

TEST(WeldMetrics, RefusesALogWhosePeaksAreMostlyTheAdcsFullScale) {
  // The paper's 275-A peaks through a 250-A range: most cycles are cut.
  const WeldMetrics m = ComputeWeldMetrics(ClippedAt(NoisyWeld(12).log, 250.0));
  const WeldMetricsWarning* warning = WarningOf(m, "current_saturated");
  ASSERT_NE(warning, nullptr);
  EXPECT_TRUE(warning->refuses_log);
  EXPECT_GT(static_cast<double>(m.current_clipped_cycles),
            kMaxClippedCycleFraction * static_cast<double>(m.cycles));
  EXPECT_THAT(warning->message, HasSubstr("250 A"));
  EXPECT_THAT(warning->message, HasSubstr("cannot be trusted"));
  EXPECT_THROW(RefuseUntrustworthyMeasures(m), InputError);
}

TEST(WeldMetrics, RefusesACurrentChannelWiredBackwards) {
  WeldLog negated = NoisyWeld(13).log;
  negated.i_w_A.Apply([](double i) { return -i; });
  const WeldMetrics m = ComputeWeldMetrics(ReadBack(negated));
  const WeldMetricsWarning* warning = WarningOf(m, "current_inverted");
  ASSERT_NE(warning, nullptr);
  EXPECT_TRUE(warning->refuses_log);
  EXPECT_THAT(warning->message, HasSubstr("weld.csv: the current channel looks inverted"));
  EXPECT_THROW(RefuseUntrustworthyMeasures(m), InputError);

  // Reversed around an offset, the current stays positive but falls while
  // the joint voltage is low.
  WeldLog mirrored = NoisyWeld(13).log;
  mirrored.i_w_A.Apply([](double i) { return 450.0 - i; });
  const WeldMetrics mirrored_m = ComputeWeldMetrics(ReadBack(mirrored));
  ASSERT_NE(WarningOf(mirrored_m, "current_inverted"), nullptr);
  EXPECT_THAT(WarningOf(mirrored_m, "current_inverted")->message,
              HasSubstr("falls in the short circuits"));

  EXPECT_EQ(WarningOf(ComputeWeldMetrics(ReadBack(NoisyWeld(13).log)), "current_inverted"),
            nullptr);
}

TEST(WeldMetrics, LeavesPhasesThatOverlapAGapOutAndSaysHowMany) {
  const testing::SyntheticWeldLog weld = NoisyWeld(14);
  const WeldLog whole = ReadBack(weld.log);
  // A hole from 0.2 ms before the fifth short circuit to 0.2 ms after it:
  // the reader sees a long step, the segmentation one long arc.
  std::size_t s = 0;
  while (weld.switch_to[s] != Phase::kShortCircuit || s < 8) ++s;
  const double hole_begin_s = weld.switch_times_s[s] - 0.2e-3;
  const double hole_end_s = weld.switch_times_s[s + 1] + 0.2e-3;
  WeldLog holed;
  holed.path = "weld.csv";
  for (std::size_t k = 0; k < whole.size(); ++k) {
    if (whole.time_s[k] > hole_begin_s && whole.time_s[k] < hole_end_s) continue;
    holed.time_s.push_back(whole.time_s[k]);
    holed.i_w_A.push_back(whole.i_w_A[k]);
    holed.u_arc_V.push_back(whole.u_arc_V[k]);
  }
  holed = ReadBack(holed);
  ASSERT_EQ(holed.gaps.size(), 1u);

  const WeldMetrics m = ComputeWeldMetrics(holed);
  EXPECT_EQ(m.sampling_gaps, 1u);
  EXPECT_NEAR(m.longest_gap_ms, (hole_end_s - hole_begin_s) * 1e3, 0.05);
  EXPECT_EQ(m.phases_excluded, 1u);  // the arc that runs across the hole
  const WeldMetricsWarning* warning = WarningOf(m, "sampling_gaps");
  ASSERT_NE(warning, nullptr);
  EXPECT_FALSE(warning->refuses_log);
  EXPECT_THAT(warning->message, HasSubstr("1 gap(s)"));
  EXPECT_THAT(warning->message, HasSubstr("1 phase(s) overlapping a gap"));

  // The measures are those of the whole log without the two arcs and the
  // short circuit that the hole merged: the same durations, to roundoff.
  std::vector<PhaseSegment> kept;
  for (const PhaseSegment& phase : SegmentPhases(whole)) {
    if (phase.end_s < hole_begin_s || phase.start_s > hole_end_s) kept.push_back(phase);
  }
  const WeldMetrics expected = ComputeWeldMetrics(whole, kept);
  EXPECT_EQ(m.short_circuits, expected.short_circuits);
  EXPECT_EQ(m.arcs, expected.arcs);
  EXPECT_EQ(m.cycles, expected.cycles);
  ExpectClose(m.ivcc, expected.ivcc);
  ExpectClose(m.t_arc_mean_ms, expected.t_arc_mean_ms);
  ExpectClose(m.didt_sc_A_per_ms, expected.didt_sc_A_per_ms);
  EXPECT_EQ(WeldMetricsToJson(m)["phases_excluded"], 1);
}

}  // namespace
}  // namespace gmaw
