#pragma once
// The excitation build's proof case: the PRBS that gmaw-codegen
// --excitation prbs --e-w-V 21.1 --amplitude-V 3 --band-low-Hz 20
// --band-high-Hz 14000 --duration-s 0.04 --seed 1 writes at 100 kHz (the
// proof checks that it still does), run through the control path's
// excitation mode with a constant current, then a current above the trip.
// The test image (qemu_prbs_main.cc) prints one record per control period;
// the host test computes the same from gmaw-sim's own excitation.

#include <cstdint>

#include "board_config.hpp"
#include "control_path.hpp"
#include "generated/gain_table.hpp"
#include "gmaw/controller/prbs_excitation.h"
#include "record_format.hpp"

namespace gmaw::fw::test {

inline constexpr double kPrbsCaseE0_V = 21.1;
inline constexpr double kPrbsCaseAmplitude_V = 3;
inline constexpr double kPrbsCaseBandLow_Hz = 20;
inline constexpr double kPrbsCaseBandHigh_Hz = 14000;
inline constexpr double kPrbsCaseDuration_s = 0.04;
inline constexpr double kPrbsCaseRate_Hz = 100000;
inline constexpr std::uint64_t kPrbsCaseSeed = 1;

inline constexpr controller::PrbsExcitationConfig kPrbsCase = {
    .order = 11u,
    .taps = 1280u,
    .initial_state = 1217u,
    .bit_samples = 3u,
    .length_samples = 4000u,
    .e_w_high_V = 0x1.81999ap+4f,
    .e_w_low_V = 0x1.21999ap+4f,
};
static_assert(controller::PrbsExcitationConfigIsValid(kPrbsCase));

// Periods run past the experiment's end (E_W 0 there), then the trip.
inline constexpr std::uint32_t kPrbsCasePeriods = 4010;
inline constexpr float kPrbsCaseCurrent_A = 150.0f;

struct PrbsCaseOutcome {
  std::uint32_t compare_after_trip = 1;
  bool tripped = false;
};

// Runs the case through a ControlPath in excitation mode; `record` gets
// each period's E_W (the excitation's own, run beside it) and CCR1.
template <class Record>
PrbsCaseOutcome RunPrbsCase(Record&& record) {
  ControlPath path;
  path.InitExcitation(kPrbsCase, gain_table::kControllerConfig, kBoard,
                      gain_table::kPwmHalfPeriodCounts, gain_table::kDutyMax);
  controller::PrbsExcitation beside;
  beside.Init(kPrbsCase);
  const std::uint32_t i_counts =
      AdcCounts(kPrbsCaseCurrent_A, kBoard.i_w_A_per_count) +
      static_cast<std::uint32_t>(kBoard.i_w_offset_counts);
  const std::uint32_t u_counts = AdcCounts(20.0f, kBoard.u_arc_V_per_count) +
                                 static_cast<std::uint32_t>(kBoard.u_arc_offset_counts);
  for (std::uint32_t k = 0; k < kPrbsCasePeriods; ++k) {
    const float e_w_V = beside.Next_V();
    const std::uint32_t compare = path.Step(i_counts, u_counts);
    record(StepRecord{k, e_w_V, compare});
  }
  // Far above any trip: the step returns 0 and latches.
  PrbsCaseOutcome outcome;
  outcome.compare_after_trip = path.Step(4095u, u_counts);
  outcome.tripped = path.tripped();
  return outcome;
}

}  // namespace gmaw::fw::test
