#pragma once
// What the residuals of a fitted phase say the model misses, from their
// statistics alone (phase_identification.h, ResidualDiagnosis), so that a
// model fitted to a process it does not describe says where it falls short:
//
// 1. Frequency: Welch's estimate of the residuals' power spectrum (Hann
//    windows of kSpectrumWindow samples inside segments), each bin over
//    the flat level of white noise of the same power. The misfit is at low
//    frequency when the lowest bin (the windows' means) exceeds the flat
//    level significantly (a slow error the model lacks); at a
//    higher frequency when a bin above them holds kPeakRatio times the
//    flat level (dynamics faster than the model's).
// 2. Time in the phase: per segment, the least-squares slopes of e and of
//    e^2 on tau = n / segment length; across segments (independent where
//    samples within one are not) their t statistics. A drift when
//    |t| >= kTrendT and the trend moves the mean by kTrendSize residual
//    rms over the phase; a growing (or shrinking) misfit when |t| >=
//    kTrendT and e^2's trend is kTrendSize of the mean square.
// 3. Delay: the sum of squares S(d) with E_W delayed by d = 0..kMaxDelay
//    samples at the fitted theta, each segment's initial current refitted
//    (one simulation per d, no refit of theta: a refit could only lower
//    S(d), so the test is conservative). d > 0 is significant when it
//    lowers S by kDelayGain of S(0) and N ln(S(0)/S(d)), over the
//    residuals' variance inflation, exceeds chi^2(1)'s 0.1 % point.

#include "gmaw/ident/phase_identification.h"
#include "ident_problem.h"
#include "ident_statistics.h"

namespace gmaw::ident_internal {

inline constexpr int kSpectrumWindow = 32;
inline constexpr int kTimeBins = 5;
inline constexpr int kMaxDelay = 5;

// Fills result->diagnosis at the model's present theta.
void DiagnoseResiduals(const PhaseModel& model, const FitPoint& point,
                       PhaseIdentification* result);

// The diagnosis in a welding engineer's words, one sentence per finding
// (none for residuals the model explains).
std::vector<std::string> DiagnosisWarnings(const PhaseIdentification& result);

}  // namespace gmaw::ident_internal
