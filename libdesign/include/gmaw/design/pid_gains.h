#pragma once
// The PID of one phase in the paper's standard form with a filtered
// derivative (INTERFACES.md, gains.json):
//
//   E_W(s) = Kp [ 1 + 1/(Ti s) + Td s / (1 + (Td/N) s) ] E(s),  e = i_ref - i
//
// which is the paper's eq. (PIDs) with k_p = Kp, k_i = Kp/Ti, k_d = Kp Td
// and derivative-filter time constant T = Td/N.

#include <string>

#include <nlohmann/json.hpp>

#include "gmaw/core/json_file.h"

namespace gmaw {

struct PidGains {
  double Kp = 1.0;      // proportional gain, V/A
  double Ti_s = 1e-3;   // integral time
  double Td_s = 0.0;    // derivative time (0: PI)
  double N = 10.0;      // derivative filter: T = Td/N

  // Throws std::invalid_argument naming the value unless Kp, Ti, N > 0 and
  // Td >= 0, all finite.
  void Validate() const;
};

// The gains a file may hold (ReadPidGains refuses others with the JSON
// path and the range; INTERFACES.md). They hold what the design searches
// (Kp in [1e-3, 1e3] V/A, N in [1, 20], zeros in [1, 1e7] rad/s) with room,
// and keep every coefficient of the firmware's table a normal float at
// any control rate of the spec's range.
struct PidGainsRanges {
  double Kp_min_V_per_A = 1e-4;
  double Kp_max_V_per_A = 1e4;
  double Ti_min_s = 1e-7;
  double Ti_max_s = 10;
  double Td_max_s = 10;  // Td in [0, Td_max]
  double N_min = 0.1;
  double N_max = 1000;
};
inline constexpr PidGainsRanges kPidGainsRanges{};

struct SwitchedPidGains {
  PidGains short_circuit;
  PidGains arc;
};

// Reads one phase's gains object ({"Kp", "Ti_s", "Td_s", "N"}); N defaults
// to 10 when absent (the paper gives none). Throws InputError with the
// JSON path of a value out of kPidGainsRanges or an unknown key.
PidGains ReadPidGains(const JsonNode& node);
nlohmann::ordered_json PidGainsToJson(const PidGains& gains);

// A gmaw-gains/1 file: "schema", "description", "short_circuit", "arc";
// any other key is refused.
SwitchedPidGains ReadGainsFile(const std::string& path);

}  // namespace gmaw
