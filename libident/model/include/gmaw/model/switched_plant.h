#pragma once
// The switched circuit of circuit_model.h advanced exactly: the one plant
// that gmaw-sim simulates, gmaw-ident predicts with and gmaw-design
// verifies on.
//
// Both phases are written as one affine system in x = [i, v_c]^T driven by
// u = [E_W, 1]^T (the constant 1 carries E_ac):
//
//   dx/dt = A x + B u
//
//   short circuit: A = [ -(R_L+R_1)/L   -1/L        ]   B = [ 1/L  0 ]
//                      [  1/C           -1/(R_2 C)  ]       [ 0    0 ]
//   arc:           A = [ -(R_L+R_arc)/L  0 ]            B = [ 1/L  -E_ac/L ]
//                      [  0              0 ]                [ 0     0      ]
//
// With E_W held constant over a step of h seconds (zero-order hold) the
// exact solution is x(t+h) = Phi x(t) + Gamma u, where
//
//   exp([A B; 0 0] h) = [Phi Gamma; 0 I]
//
// computed with Eigen's matrix exponential (no Euler or Runge-Kutta step).

#include <Eigen/Core>

#include "gmaw/model/circuit_model.h"

namespace gmaw {

// The exact zero-order-hold discretisation of one phase for one step h.
struct DiscretePhase {
  Eigen::Matrix2d Phi = Eigen::Matrix2d::Identity();
  Eigen::Matrix2d Gamma = Eigen::Matrix2d::Zero();
  double step_s = 0;

  // x <- Phi x + Gamma [E_W, 1]^T
  Eigen::Vector2d Step(const Eigen::Vector2d& x, double e_w_V) const {
    return Phi * x + Gamma.col(0) * e_w_V + Gamma.col(1);
  }
};

// Continuous-time A and B of a phase (see above).
void ContinuousPhaseMatrices(const CircuitModel& model, Phase phase,
                             Eigen::Matrix2d* A, Eigen::Matrix2d* B);

// Exact discretisation of a phase over `step_s` (> 0).
DiscretePhase DiscretisePhase(const CircuitModel& model, Phase phase,
                              double step_s);

// Joint voltage u_arc of a phase in state x = [i, v_c].
double JointVoltage_V(const CircuitModel& model, Phase phase,
                      const Eigen::Vector2d& x);

// The switched plant with its state: current continuous across a switch,
// v_c = 0 at each short-circuit onset. Steps of any length (switching
// instants are not tied to a sample grid); the discretisation of the last
// two step lengths used is cached, so a fixed-step loop costs one 2x2
// multiply per step.
class SwitchedPlant {
 public:
  explicit SwitchedPlant(const CircuitModel& model,
                         Phase phase = Phase::kArc, double current_A = 0.0);

  // Changes phase at the present instant. Entering a short circuit
  // discharges C (v_c = 0); the current is left as it is.
  void SwitchTo(Phase phase);
  // Advances the state by `duration_s` with E_W held at `e_w_V`.
  void Advance(double e_w_V, double duration_s);
  // Sets the state directly (start of a simulation or of a segment).
  void Reset(Phase phase, double current_A, double capacitor_voltage_V = 0.0);

  Phase phase() const { return phase_; }
  double current_A() const { return x_(0); }
  double capacitor_voltage_V() const { return x_(1); }
  double joint_voltage_V() const { return JointVoltage_V(model_, phase_, x_); }
  const CircuitModel& model() const { return model_; }

 private:
  const DiscretePhase& Discretisation(double step_s);

  CircuitModel model_;
  Phase phase_;
  Eigen::Vector2d x_;
  // Small cache: [phase][slot], most recently used step lengths.
  DiscretePhase cache_[2][2];
  int next_slot_[2] = {0, 0};
};

}  // namespace gmaw
