#include "gmaw/design/pid_gains.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "gmaw/core/json_keys.h"
#include "gmaw/core/json_range.h"

namespace gmaw {

void PidGains::Validate() const {
  const bool ok = std::isfinite(Kp) && Kp > 0 && std::isfinite(Ti_s) &&
                  Ti_s > 0 && std::isfinite(Td_s) && Td_s >= 0 &&
                  std::isfinite(N) && N > 0;
  if (!ok) {
    std::ostringstream message;
    message << "PID gains: Kp = " << Kp << ", Ti_s = " << Ti_s
            << ", Td_s = " << Td_s << ", N = " << N
            << " (need Kp, Ti_s, N > 0 and Td_s >= 0, all finite)";
    throw std::invalid_argument(message.str());
  }
}

PidGains ReadPidGains(const JsonNode& node) {
  const PidGainsRanges& r = kPidGainsRanges;
  PidGains gains;
  gains.Kp = node.At("Kp").PositiveNumber();
  NumberInRange(node.At("Kp"), r.Kp_min_V_per_A, r.Kp_max_V_per_A, "V/A");
  gains.Ti_s = node.At("Ti_s").PositiveNumber();
  NumberInRange(node.At("Ti_s"), r.Ti_min_s, r.Ti_max_s, "s");
  gains.Td_s = node.At("Td_s").NonNegativeNumber();
  NumberInRange(node.At("Td_s"), 0, r.Td_max_s, "s");
  if (const auto n = node.Find("N")) {
    gains.N = n->PositiveNumber();
    NumberInRange(*n, r.N_min, r.N_max, "");
  }
  RejectUnknownKeys(node, {"Kp", "Ti_s", "Td_s", "N"});
  return gains;
}

nlohmann::ordered_json PidGainsToJson(const PidGains& gains) {
  nlohmann::ordered_json json;
  json["Kp"] = gains.Kp;
  json["Ti_s"] = gains.Ti_s;
  json["Td_s"] = gains.Td_s;
  json["N"] = gains.N;
  return json;
}

SwitchedPidGains ReadGainsFile(const std::string& path) {
  const JsonDocument document = JsonDocument::Load(path);
  const JsonNode root = document.root();
  root.RequireSchema("gmaw-gains/1");
  SwitchedPidGains gains;
  gains.short_circuit = ReadPidGains(root.At("short_circuit"));
  gains.arc = ReadPidGains(root.At("arc"));
  RejectUnknownKeys(root, {"schema", "description", "short_circuit", "arc"});
  return gains;
}

}  // namespace gmaw
