#include "gmaw/model/circuit_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "gmaw/core/json_file.h"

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
  CircuitModel model;
  const JsonNode known = root.At("known");
  model.known.L_H = known.At("L_H").PositiveNumber();
  model.known.RL_ohm = known.At("RL_ohm").PositiveNumber();
  const JsonNode sc = root.At("short_circuit").At("parameters");
  model.short_circuit.R1_ohm = sc.At("R1_ohm").PositiveNumber();
  model.short_circuit.R2_ohm = sc.At("R2_ohm").PositiveNumber();
  model.short_circuit.C_F = sc.At("C_F").PositiveNumber();
  const JsonNode arc = root.At("arc").At("parameters");
  model.arc.R_arc_ohm = arc.At("R_arc_ohm").PositiveNumber();
  model.arc.E_ac_V = arc.At("E_ac_V").NonNegativeNumber();
  return model;
}

}  // namespace gmaw
