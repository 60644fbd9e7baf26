#pragma once
// Offline detection of the short-circuit and arc phases in a weld log.
//
// A short circuit begins when u_arc falls below the threshold (14.4 V, the
// paper's) and ends when u_arc rises above threshold + hysteresis; the
// current's gradient confirms each switch (rising in a short circuit,
// falling after re-ignition), phases shorter than their minimum duration
// are glitches and are merged into their neighbours, and a long short
// circuit whose voltage creeps up toward the threshold is not cut in two.
// Partial phases at the log's two ends are dropped.
//
// In detail (phase_segmentation.cc): a candidate short circuit is a
// contact if its median u_arc is under half the threshold (no arc burns
// there) or its current rises significantly (a t test on the
// least-squares slope, so it adapts to the log's noise and rate); others
// are dips of the arc. A candidate arc without a re-ignition's jump of
// u_arc (a step far above the noise's) whose current does not fall is
// still the bridge; one whose largest jump lies after its start, with the
// current rising up to it, re-ignites at that jump.

#include <cstddef>
#include <string>
#include <vector>

#include "gmaw/model/circuit_model.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {

struct SegmentationOptions {
  double threshold_V = 14.4;          // u_arc below it: short circuit
  double hysteresis_V = 2.0;          // u_arc above threshold + this: arc
  double min_short_circuit_s = 0.1e-3;
  double min_arc_s = 0.2e-3;
};

// The accepted range of SegmentationOptions::threshold_V: (0, 100] V. The
// joint voltage stays under the source's E_W, which is at most 100 V
// (200 V x the 50 % duty limit, INTERFACES.md); a threshold outside it
// finds no phase, or every sample a short circuit.
inline constexpr double kMaxThreshold_V = 100.0;

// "" if `threshold_V` is a finite number in (0, kMaxThreshold_V]; what is
// wrong with it otherwise, with the accepted range.
std::string ThresholdVoltageProblem(double threshold_V);

// One phase: samples [begin, end) of the log. The switch that started it
// lies between samples begin-1 and begin.
struct PhaseSegment {
  Phase phase = Phase::kArc;
  std::size_t begin = 0;
  std::size_t end = 0;
  double start_s = 0;  // time of sample `begin`
  double end_s = 0;    // time of sample `end` (or of the last sample + dt)
  std::size_t size() const { return end - begin; }
  double duration_s() const { return end_s - start_s; }
};

// The complete phases of the log in time order, alternating. Needs the
// log's joint voltage and current; throws InputError otherwise.
std::vector<PhaseSegment> SegmentPhases(const WeldLog& log,
                                        const SegmentationOptions& options = {});

}  // namespace gmaw
