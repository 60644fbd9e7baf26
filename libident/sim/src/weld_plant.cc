#include "gmaw/sim/weld_plant.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace gmaw {

CircuitWeldPlant::CircuitWeldPlant(const CircuitModel& model,
                                   const MetalTransferOptions& transfer,
                                   std::uint64_t transfer_seed, double initial_current_A,
                                   double step_s)
    : model_(model),
      plant_(model, Phase::kArc, initial_current_A),
      transfer_(MakeMetalTransfer(transfer, transfer_seed)),
      step_s_(step_s),
      peak_A_(initial_current_A) {
  transfer_->BeginPhase(Phase::kArc, 0.0, plant_.current_A());
}

void CircuitWeldPlant::Advance(double e_w_V, double t_end_s,
                               std::vector<SwitchingInstant>* switches) {
  const double t_start = t_s_;
  double t = t_start;
  // Steps of the usual length all use the one discretisation (t_end -
  // t_start varies in its last bits).
  const bool usual = std::abs((t_end_s - t_start) - step_s_) <= 1e-9 * step_s_;
  while (true) {
    const double i_start = plant_.current_A();
    const double v_start = plant_.capacitor_voltage_V();
    const Phase phase = plant_.phase();
    plant_.Advance(e_w_V, t == t_start && usual ? step_s_ : t_end_s - t);
    const auto end = transfer_->Advance(t_end_s, plant_.current_A());
    if (!end) break;
    plant_.Reset(phase, i_start, v_start);
    plant_.Advance(e_w_V, *end - t);
    peak_A_ = std::max(peak_A_, plant_.current_A());
    const Phase next = phase == Phase::kArc ? Phase::kShortCircuit : Phase::kArc;
    plant_.SwitchTo(next);
    switches->push_back({*end, next});
    transfer_->BeginPhase(next, *end, plant_.current_A());
    t = *end;
  }
  peak_A_ = std::max(peak_A_, plant_.current_A());
  t_s_ = t_end_s;
}

double CircuitWeldPlant::SteadyArcSourceVoltage_V(double current_A) const {
  return model_.arc.E_ac_V + (model_.known.RL_ohm + model_.arc.R_arc_ohm) * current_A;
}

void CircuitWeldPlant::SetModel(const CircuitModel& model) {
  ValidateCircuitModel(model);
  const Phase phase = plant_.phase();
  const double i_A = plant_.current_A();
  const double v_c_V = plant_.capacitor_voltage_V();
  model_ = model;
  plant_ = SwitchedPlant(model_, phase, i_A);
  plant_.Reset(phase, i_A, v_c_V);
}

SetPointWeldPlant::SetPointWeldPlant(ModelAt model_at, double update_period_s,
                                     const MetalTransferOptions& transfer,
                                     std::uint64_t transfer_seed, double initial_current_A,
                                     double step_s)
    : model_at_(std::move(model_at)),
      update_period_s_(update_period_s),
      plant_(model_at_(0.0), transfer, transfer_seed, initial_current_A, step_s) {
  if (!(std::isfinite(update_period_s) && update_period_s > 0)) {
    throw std::invalid_argument("SetPointWeldPlant: update_period_s = " +
                                std::to_string(update_period_s) + " must be finite and > 0");
  }
}

void SetPointWeldPlant::Advance(double e_w_V, double t_end_s,
                                std::vector<SwitchingInstant>* switches) {
  // The update instants k T_u, compared with a tolerance of a nanosecond's
  // fraction of the period (the loop's instants are k / rate in double).
  const double now = plant_.time_s();
  const double due = static_cast<double>(next_update_) * update_period_s_;
  if (now >= due - 1e-9 * update_period_s_) {
    plant_.SetModel(model_at_(now));
    ++updates_;
    next_update_ = static_cast<std::uint64_t>(std::floor(now / update_period_s_ + 1e-9)) + 1;
  }
  plant_.Advance(e_w_V, t_end_s, switches);
}

}  // namespace gmaw
