#include "gmaw/model/circuit_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "gmaw/core/json_file.h"
#include "gmaw/core/json_keys.h"
#include "gmaw/core/json_range.h"

namespace gmaw {

const char* PhaseKey(Phase phase) {
  return phase == Phase::kShortCircuit ? "short_circuit" : "arc";
}

const char* PhaseName(Phase phase) {
  return phase == Phase::kShortCircuit ? "short circuit" : "arc";
}

namespace {

void RequirePositive(const char* name, double value) {
  if (!(std::isfinite(value) && value > 0)) {
    std::ostringstream message;
    message << "circuit model: " << name << " = " << value
            << " must be finite and positive";
    throw std::invalid_argument(message.str());
  }
}

}  // namespace

void ValidateCircuitModel(const CircuitModel& model) {
  RequirePositive("L_H", model.known.L_H);
  RequirePositive("RL_ohm", model.known.RL_ohm);
  RequirePositive("R1_ohm", model.short_circuit.R1_ohm);
  RequirePositive("R2_ohm", model.short_circuit.R2_ohm);
  RequirePositive("C_F", model.short_circuit.C_F);
  RequirePositive("R_arc_ohm", model.arc.R_arc_ohm);
  if (!(std::isfinite(model.arc.E_ac_V) && model.arc.E_ac_V >= 0)) {
    throw std::invalid_argument("circuit model: E_ac_V = " +
                                std::to_string(model.arc.E_ac_V) +
                                " must be finite and >= 0");
  }
}

CircuitModel ReadCircuitModel(const std::string& path) {
  const JsonDocument document = JsonDocument::Load(path);
  const JsonNode root = document.root();
  root.RequireSchema("gmaw-model/1");
  const CircuitModelRanges& r = kCircuitModelRanges;
  // A positive number within its range.
  const auto read = [](const JsonNode& parent, std::string_view key, double lo, double hi,
                       std::string_view unit) {
    const JsonNode node = parent.At(key);
    lo > 0 ? node.PositiveNumber() : node.NonNegativeNumber();
    return NumberInRange(node, lo, hi, unit);
  };
  CircuitModel model;
  const JsonNode known = root.At("known");
  model.known.L_H = read(known, "L_H", r.L_min_H, r.L_max_H, "H");
  model.known.RL_ohm = read(known, "RL_ohm", r.resistance_min_ohm, r.resistance_max_ohm, "ohm");
  const JsonNode sc = root.At("short_circuit").At("parameters");
  model.short_circuit.R1_ohm =
      read(sc, "R1_ohm", r.resistance_min_ohm, r.resistance_max_ohm, "ohm");
  model.short_circuit.R2_ohm =
      read(sc, "R2_ohm", r.resistance_min_ohm, r.resistance_max_ohm, "ohm");
  model.short_circuit.C_F = read(sc, "C_F", r.C_min_F, r.C_max_F, "F");
  const JsonNode arc = root.At("arc").At("parameters");
  model.arc.R_arc_ohm =
      read(arc, "R_arc_ohm", r.resistance_min_ohm, r.resistance_max_ohm, "ohm");
  model.arc.E_ac_V = read(arc, "E_ac_V", 0, r.E_ac_max_V, "V");
  // Every key gmaw-ident writes (ident/model_file.h) and "description";
  // "set_point" and "operating_points" (the family across the procedure,
  // operating_points.h) are read by ReadModelFamily.
  RejectUnknownKeys(root, {"schema", "description", "known", "short_circuit", "arc", "fit",
                           "identification", "sources", "validation", "verdict",
                           "statistics", "set_point", "operating_points"});
  RejectUnknownKeys(known, {"L_H", "RL_ohm"});
  for (const char* phase : {"short_circuit", "arc"}) {
    RejectUnknownKeys(root.At(phase),
                      {"parameters", "std_error", "relative_std_error", "ci95", "correlation",
                       "fit", "residuals", "diagnosis", "excluded", "solver", "warnings"});
  }
  RejectUnknownKeys(sc, {"R1_ohm", "R2_ohm", "C_F"});
  RejectUnknownKeys(arc, {"R_arc_ohm", "E_ac_V"});
  return model;
}

}  // namespace gmaw
