#pragma once
// A welding process as the source's controller meets it: E_W commanded in,
// the weld current and the joint voltage out (as the sensors hand them to
// the ADC, and as they truly are), the phase switching by itself. The
// closed loop (gmaw/design/closed_loop_simulation.h) runs the firmware's
// controller around any plant behind this interface: the identified
// switched circuit (CircuitWeldPlant, below) or the physical process
// (physical_process.h).

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "gmaw/model/circuit_model.h"
#include "gmaw/model/switched_plant.h"
#include "gmaw/sim/metal_transfer.h"

namespace gmaw {

// The phase entered at t_s.
struct SwitchingInstant {
  double t_s = 0;
  Phase phase = Phase::kArc;
};

class WeldPlant {
 public:
  virtual ~WeldPlant() = default;

  // The true weld current and joint voltage (contact tip to work) now.
  virtual double current_A() const = 0;
  virtual double joint_voltage_V() const = 0;
  // What the current and voltage sensors give the ADC now (before its
  // noise and quantisation: acquisition.h).
  virtual double sensed_current_A() const = 0;
  virtual double sensed_voltage_V() const = 0;
  virtual Phase phase() const = 0;
  // The highest true current so far, between the sampling instants too.
  virtual double peak_current_A() const = 0;
  // Advances from the present instant to t_end_s (> now) with E_W
  // commanded at e_w_V throughout, appending every switch inside to
  // `switches`.
  virtual void Advance(double e_w_V, double t_end_s,
                       std::vector<SwitchingInstant>* switches) = 0;
  // The E_W that holds the arc steady at `current_A` just after a
  // re-ignition: a closed loop's first command.
  virtual double SteadyArcSourceVoltage_V(double current_A) const = 0;
};

// The switched circuit (switched_plant.h), exact under the hold, switched
// by a metal-transfer model at exact instants: a phase end inside a step is
// placed by re-advancing the plant to it, switching (current continuous,
// v_c = 0 at a short-circuit onset) and doing the rest in the new phase.
// Its sensors are ideal (sensed = true). Starts at t = 0 at a re-ignition,
// in the arc at `initial_current_A`.
class CircuitWeldPlant final : public WeldPlant {
 public:
  // `step_s`: the length of most Advance calls, whose discretisation the
  // plant caches.
  CircuitWeldPlant(const CircuitModel& model, const MetalTransferOptions& transfer,
                   std::uint64_t transfer_seed, double initial_current_A, double step_s);

  double current_A() const override { return plant_.current_A(); }
  double joint_voltage_V() const override { return plant_.joint_voltage_V(); }
  double sensed_current_A() const override { return plant_.current_A(); }
  double sensed_voltage_V() const override { return plant_.joint_voltage_V(); }
  Phase phase() const override { return plant_.phase(); }
  double peak_current_A() const override { return peak_A_; }
  void Advance(double e_w_V, double t_end_s,
               std::vector<SwitchingInstant>* switches) override;
  double SteadyArcSourceVoltage_V(double current_A) const override;

  // The circuit's parameters changed at the present instant (the known
  // values and the phases' parameters; the state, the phase, the metal
  // transfer and the time carried over: the current and the capacitor's
  // voltage are continuous). Throws std::invalid_argument for an invalid
  // model.
  void SetModel(const CircuitModel& model);
  const CircuitModel& model() const { return model_; }
  double time_s() const { return t_s_; }

 private:
  CircuitModel model_;
  SwitchedPlant plant_;
  std::unique_ptr<MetalTransfer> transfer_;
  double step_s_;
  double t_s_ = 0;
  double peak_A_;
};

// The switched circuit across a welding procedure whose set-point moves
// (a wire-feed ramp): its parameters are `model_at(t)` (e.g. a model
// family at the set-point of the instant, operating_points.h), taken at
// t = 0 and then at the first Advance at or after each instant
// k update_period_s, the state carried over (CircuitWeldPlant::SetModel).
// Held between updates: with the set-point input's 1 kHz sampling a ramp
// of 6 m/min over 0.5 s moves the parameters by 1/500 of the family's
// range per update.
class SetPointWeldPlant final : public WeldPlant {
 public:
  using ModelAt = std::function<CircuitModel(double t_s)>;
  // Throws std::invalid_argument unless update_period_s is finite and > 0.
  SetPointWeldPlant(ModelAt model_at, double update_period_s,
                    const MetalTransferOptions& transfer, std::uint64_t transfer_seed,
                    double initial_current_A, double step_s);

  double current_A() const override { return plant_.current_A(); }
  double joint_voltage_V() const override { return plant_.joint_voltage_V(); }
  double sensed_current_A() const override { return plant_.sensed_current_A(); }
  double sensed_voltage_V() const override { return plant_.sensed_voltage_V(); }
  Phase phase() const override { return plant_.phase(); }
  double peak_current_A() const override { return plant_.peak_current_A(); }
  void Advance(double e_w_V, double t_end_s,
               std::vector<SwitchingInstant>* switches) override;
  double SteadyArcSourceVoltage_V(double current_A) const override {
    return plant_.SteadyArcSourceVoltage_V(current_A);
  }
  const CircuitModel& model() const { return plant_.model(); }
  std::size_t updates() const { return updates_; }  // models taken after t = 0

 private:
  ModelAt model_at_;
  double update_period_s_;
  CircuitWeldPlant plant_;
  std::uint64_t next_update_ = 1;
  std::size_t updates_ = 0;
};

}  // namespace gmaw
