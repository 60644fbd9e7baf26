#include "gmaw/model/switched_plant.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

namespace gmaw {

void ContinuousPhaseMatrices(const CircuitModel& model, Phase phase,
                             Eigen::Matrix2d* A, Eigen::Matrix2d* B) {
  const double L = model.known.L_H;
  const double RL = model.known.RL_ohm;
  A->setZero();
  B->setZero();
  (*B)(0, 0) = 1.0 / L;
  if (phase == Phase::kShortCircuit) {
    const auto& sc = model.short_circuit;
    (*A)(0, 0) = -(RL + sc.R1_ohm) / L;
    (*A)(0, 1) = -1.0 / L;
    (*A)(1, 0) = 1.0 / sc.C_F;
    (*A)(1, 1) = -1.0 / (sc.R2_ohm * sc.C_F);
  } else {
    (*A)(0, 0) = -(RL + model.arc.R_arc_ohm) / L;
    (*B)(0, 1) = -model.arc.E_ac_V / L;
  }
}

DiscretePhase DiscretisePhase(const CircuitModel& model, Phase phase,
                              double step_s) {
  if (!(step_s > 0) || !std::isfinite(step_s)) {
    throw std::invalid_argument("DiscretisePhase: step_s = " +
                                std::to_string(step_s) + " must be > 0");
  }
  Eigen::Matrix2d A, B;
  ContinuousPhaseMatrices(model, phase, &A, &B);
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  M.topLeftCorner<2, 2>() = A * step_s;
  M.topRightCorner<2, 2>() = B * step_s;
  const Eigen::Matrix4d E = M.exp();
  DiscretePhase discrete;
  discrete.Phi = E.topLeftCorner<2, 2>();
  discrete.Gamma = E.topRightCorner<2, 2>();
  discrete.step_s = step_s;
  return discrete;
}

double JointVoltage_V(const CircuitModel& model, Phase phase,
                      const Eigen::Vector2d& x) {
  if (phase == Phase::kShortCircuit) {
    return model.short_circuit.R1_ohm * x(0) + x(1);
  }
  return model.arc.E_ac_V + model.arc.R_arc_ohm * x(0);
}

SwitchedPlant::SwitchedPlant(const CircuitModel& model, Phase phase,
                             double current_A)
    : model_(model), phase_(phase), x_(current_A, 0.0) {
  ValidateCircuitModel(model_);
}

void SwitchedPlant::SwitchTo(Phase phase) {
  if (phase == Phase::kShortCircuit && phase_ != Phase::kShortCircuit) {
    x_(1) = 0.0;
  }
  if (phase == Phase::kArc) x_(1) = 0.0;  // C is out of the arc's circuit
  phase_ = phase;
}

void SwitchedPlant::Reset(Phase phase, double current_A,
                          double capacitor_voltage_V) {
  phase_ = phase;
  x_ = Eigen::Vector2d(current_A,
                       phase == Phase::kShortCircuit ? capacitor_voltage_V : 0.0);
}

const DiscretePhase& SwitchedPlant::Discretisation(double step_s) {
  const int p = phase_ == Phase::kShortCircuit ? 0 : 1;
  for (auto& entry : cache_[p]) {
    if (entry.step_s == step_s) return entry;
  }
  DiscretePhase& slot = cache_[p][next_slot_[p]];
  next_slot_[p] ^= 1;
  slot = DiscretisePhase(model_, phase_, step_s);
  return slot;
}

void SwitchedPlant::Advance(double e_w_V, double duration_s) {
  if (duration_s == 0) return;
  x_ = Discretisation(duration_s).Step(x_, e_w_V);
}

}  // namespace gmaw
