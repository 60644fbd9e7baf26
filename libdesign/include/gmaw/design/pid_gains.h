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

struct SwitchedPidGains {
  PidGains short_circuit;
  PidGains arc;
};

// Reads one phase's gains object ({"Kp", "Ti_s", "Td_s", "N"}); N defaults
// to 10 when absent (the paper gives none). Throws InputError with the
// JSON path.
PidGains ReadPidGains(const JsonNode& node);
nlohmann::ordered_json PidGainsToJson(const PidGains& gains);

// A gmaw-gains/1 file.
SwitchedPidGains ReadGainsFile(const std::string& path);

}  // namespace gmaw
