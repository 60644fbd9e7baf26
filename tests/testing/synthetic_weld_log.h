#pragma once
// Piecewise weld logs whose switching instants and slopes are known
// exactly, for the tests of the reader, the segmentation and the metrics.
//
// The current is piecewise linear: in a short circuit it ramps up at
// sc_slope_A_per_s from its value at onset; in an arc it ramps down at
// arc_slope_A_per_s from its value at re-ignition and is held at floor_A
// once there (the controlled waveform of INTERFACES.md's spec). The joint
// voltage follows the model of INTERFACES.md with v_c(t) replaced by a
// linear creep:
//   short circuit:  u_arc = R1 i + creep_V_per_s (t - t_sc)
//   arc:            u_arc = E_ac + R_arc i
// Phase durations are log-normal (gmaw::Random, fixed seed) with the means
// and standard deviations of the paper's table 7, clipped below; the
// switching instants fall anywhere between samples. Optional white noise,
// and optional dips of the arc voltage below the threshold that are not
// short circuits (the current goes on as in the arc).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "gmaw/model/circuit_model.h"
#include "gmaw/log/phase_segmentation.h"
#include "gmaw/core/random.h"
#include "gmaw/log/weld_log.h"

namespace gmaw::testing {

struct SyntheticWeldOptions {
  std::uint64_t seed = 1;
  double rate_Hz = 50e3;
  double duration_s = 1.0;  // about; the log ends inside an arc
  double arc_mean_s = 12.6e-3, arc_sd_s = 6.8e-3, arc_min_s = 1.0e-3;
  double sc_mean_s = 2.5e-3, sc_sd_s = 1.5e-3, sc_min_s = 0.5e-3;
  double sc_slope_A_per_s = 55e3;
  double arc_slope_A_per_s = -22e3;
  double floor_A = 137;
  double R1_ohm = 0.010;
  double creep_V_per_s = 0;  // how fast the bridge's voltage creeps up
  double R_arc_ohm = 0.088;
  double E_ac_V = 11.0;
  double current_noise_sd_A = 0;
  double voltage_noise_sd_V = 0;
  // Arc-voltage dips: in each arc, with this probability, one dip to
  // dip_V lasting dip_duration_s, starting dip_delay_s after re-ignition,
  // if the arc lasts 0.5 ms longer than that (a dip that runs into the
  // next short circuit has no switching instant to know).
  double dip_probability = 0;
  double dip_V = 12.0;
  double dip_delay_s = 1e-3;
  double dip_duration_s = 0.3e-3;
};

struct SyntheticWeldLog {
  WeldLog log;
  // The switching instants in time order and the phase each one starts;
  // the log begins inside an arc at t = 0.
  std::vector<double> switch_times_s;
  std::vector<Phase> switch_to;
  // The first sample of the phase each switch starts.
  std::vector<std::size_t> switch_samples;
};

inline SyntheticWeldLog MakeSyntheticWeldLog(const SyntheticWeldOptions& options) {
  Random random(options.seed);
  SyntheticWeldLog result;
  // The first arc is partial: it began before the log.
  double t_switch = random.Uniform(0.2, 1.0) * options.arc_mean_s;
  std::vector<double> phase_starts = {0.0};
  while (t_switch < options.duration_s) {
    const Phase next = result.switch_to.size() % 2 == 0 ? Phase::kShortCircuit : Phase::kArc;
    result.switch_times_s.push_back(t_switch);
    result.switch_to.push_back(next);
    const bool sc = next == Phase::kShortCircuit;
    const double duration =
        std::max(sc ? options.sc_min_s : options.arc_min_s,
                 random.LogNormal(sc ? options.sc_mean_s : options.arc_mean_s,
                                  sc ? options.sc_sd_s : options.arc_sd_s));
    t_switch += duration;
  }
  // End in the middle of the last phase, so that its start is a switch
  // that can be seen.
  if (result.switch_to.back() == Phase::kShortCircuit) {
    result.switch_times_s.push_back(t_switch);
    result.switch_to.push_back(Phase::kArc);
    t_switch += options.arc_mean_s;
  }
  const double end_s = 0.5 * (result.switch_times_s.back() + t_switch);
  std::vector<bool> dipped(result.switch_times_s.size(), false);
  constexpr double kDipClearance_s = 0.5e-3;
  for (std::size_t s = 0; s + 1 < dipped.size(); ++s) {
    const bool fits = result.switch_times_s[s + 1] - result.switch_times_s[s] >=
                      options.dip_delay_s + options.dip_duration_s + kDipClearance_s;
    dipped[s] = result.switch_to[s] == Phase::kArc && random.Uniform() < options.dip_probability &&
                fits;
  }

  WeldLog& log = result.log;
  log.path = "synthetic.csv";
  const double dt = 1.0 / options.rate_Hz;
  std::size_t next_switch = 0;
  Phase phase = Phase::kArc;
  double phase_start = 0;
  double current_at_start = options.floor_A;
  double current = options.floor_A;
  bool dip_here = false;
  for (std::uint64_t k = 0;; ++k) {
    const double t = static_cast<double>(k) / options.rate_Hz;
    if (t >= end_s) break;
    while (next_switch < result.switch_times_s.size() &&
           result.switch_times_s[next_switch] <= t) {
      // The current at the switch instant, from the phase that ends.
      const double t_sw = result.switch_times_s[next_switch];
      current_at_start =
          phase == Phase::kShortCircuit
              ? current_at_start + options.sc_slope_A_per_s * (t_sw - phase_start)
              : std::max(options.floor_A,
                         current_at_start + options.arc_slope_A_per_s * (t_sw - phase_start));
      phase = result.switch_to[next_switch];
      phase_start = t_sw;
      dip_here = dipped[next_switch];
      result.switch_samples.push_back(k);
      ++next_switch;
    }
    const double since = t - phase_start;
    double u = 0;
    if (phase == Phase::kShortCircuit) {
      current = current_at_start + options.sc_slope_A_per_s * since;
      u = options.R1_ohm * current + options.creep_V_per_s * since;
    } else {
      current = std::max(options.floor_A, current_at_start + options.arc_slope_A_per_s * since);
      u = options.E_ac_V + options.R_arc_ohm * current;
      if (dip_here && since >= options.dip_delay_s &&
          since < options.dip_delay_s + options.dip_duration_s) {
        u = options.dip_V;
      }
    }
    log.time_s.push_back(t);
    log.i_w_A.push_back(current + options.current_noise_sd_A * random.Normal());
    log.u_arc_V.push_back(u + options.voltage_noise_sd_V * random.Normal());
  }
  log.sample_time_s = dt;
  log.rate_Hz = options.rate_Hz;
  return result;
}

// How a segmentation compares with the known switches: a switch is found
// when a detected boundary (a phase's first sample, or the last phase's
// end) lies within `tolerance_samples` of its first sample and the
// phases agree; a detected boundary that matches no switch is invented.
struct BoundaryScore {
  std::size_t switches = 0;
  std::size_t found = 0;
  std::size_t invented = 0;
  double found_fraction() const {
    return switches == 0 ? 1.0 : static_cast<double>(found) / static_cast<double>(switches);
  }
};

inline BoundaryScore ScoreBoundaries(const std::vector<std::size_t>& switch_samples,
                                     const std::vector<Phase>& switch_to,
                                     const std::vector<PhaseSegment>& phases,
                                     std::size_t tolerance_samples = 1) {
  struct Boundary {
    std::size_t sample;
    Phase to;
  };
  std::vector<Boundary> detected;
  for (const PhaseSegment& phase : phases) detected.push_back({phase.begin, phase.phase});
  if (!phases.empty()) {
    const Phase after =
        phases.back().phase == Phase::kArc ? Phase::kShortCircuit : Phase::kArc;
    detected.push_back({phases.back().end, after});
  }
  BoundaryScore score;
  score.switches = switch_samples.size();
  std::vector<bool> used(detected.size(), false);
  for (std::size_t s = 0; s < switch_samples.size(); ++s) {
    for (std::size_t d = 0; d < detected.size(); ++d) {
      const auto distance = static_cast<std::size_t>(
          std::llabs(static_cast<long long>(detected[d].sample) -
                     static_cast<long long>(switch_samples[s])));
      if (!used[d] && distance <= tolerance_samples && detected[d].to == switch_to[s]) {
        used[d] = true;
        ++score.found;
        break;
      }
    }
  }
  score.invented = static_cast<std::size_t>(std::count(used.begin(), used.end(), false));
  return score;
}

inline BoundaryScore ScoreBoundaries(const SyntheticWeldLog& truth,
                                     const std::vector<PhaseSegment>& phases,
                                     std::size_t tolerance_samples = 1) {
  return ScoreBoundaries(truth.switch_samples, truth.switch_to, phases, tolerance_samples);
}

}  // namespace gmaw::testing
