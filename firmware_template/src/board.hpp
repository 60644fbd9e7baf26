#pragma once
// The facts of the power source's board that the design does not know:
// how the ADC's counts map to amperes and volts, where the current trips,
// and the source voltage at full duty. They are the machine file's
// (machine.json), written by gmaw-codegen into generated/gain_table.hpp
// (board_config.hpp), so that one template serves boards with other
// sensors.
//
//   i_W   = (counts_I - i_w_offset_counts)   i_w_A_per_count
//   U_arc = (counts_U - u_arc_offset_counts) u_arc_V_per_count
//   E_W   = full_duty_e_w_V duty              (200 V on the Intellimig500)

namespace gmaw::fw {

struct BoardConfig {
  float i_w_A_per_count = 0.0f;
  float i_w_offset_counts = 0.0f;
  float u_arc_V_per_count = 0.0f;
  float u_arc_offset_counts = 0.0f;
  float overcurrent_trip_A = 0.0f;  // measured i_W above this: safe state
  float full_duty_e_w_V = 0.0f;
};

constexpr bool BoardConfigIsValid(const BoardConfig& b) {
  return b.i_w_A_per_count > 0.0f && b.u_arc_V_per_count > 0.0f &&
         b.i_w_offset_counts >= 0.0f && b.u_arc_offset_counts >= 0.0f &&
         b.overcurrent_trip_A > 0.0f && b.full_duty_e_w_V > 0.0f;
}

}  // namespace gmaw::fw
