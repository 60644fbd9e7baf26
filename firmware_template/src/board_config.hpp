#pragma once
// The board's facts as the machine file (machine.json, through
// gmaw-codegen) wrote them into generated/gain_table.hpp: the ADC's
// scaling, the trip and the source voltage at full duty (board.hpp says
// what each one means), and the set-point input's scaling and filter.

#include "board.hpp"
#include "generated/gain_table.hpp"
#include "set_point_input.hpp"

namespace gmaw::fw {

inline constexpr BoardConfig kBoard = {
    .i_w_A_per_count = gain_table::kCurrentA_per_count,
    .i_w_offset_counts = gain_table::kCurrentOffset_counts,
    .u_arc_V_per_count = gain_table::kVoltageV_per_count,
    .u_arc_offset_counts = gain_table::kVoltageOffset_counts,
    .overcurrent_trip_A = gain_table::kOvercurrentTrip_A,
    .full_duty_e_w_V = gain_table::kFullDutyE_W_V,
};
static_assert(BoardConfigIsValid(kBoard), "machine.json's board parameters out of range");

// The operator's set-point input (machine.json's set_point_input), read by
// the main loop of a scheduled build (set_point_input.hpp).
inline constexpr SetPointInputConfig kSetPointInput = {
    .per_count = gain_table::kSetPointPerCount,
    .offset_counts = gain_table::kSetPointOffset_counts,
    .filter = gain_table::kSetPointFilter,
};
static_assert(SetPointInputConfigIsValid(kSetPointInput),
              "machine.json's set-point input out of range");

}  // namespace gmaw::fw
