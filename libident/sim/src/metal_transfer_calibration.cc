// CalibrateCoupledTransfer (metal_transfer.h): the laws of the pinch
// threshold P* and the gap G* that give, along the nominal open-loop cycle,
// the durations of the renewal laws.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "gmaw/sim/metal_transfer.h"
#include "gmaw/model/switched_plant.h"

namespace gmaw {

namespace {

// Step of the tabulated nominal integrals: 1 us, fifty times finer than the
// sampling at 50 kHz, so the linear interpolation between table entries is
// far below the spread of the laws.
constexpr double kTableStep_s = 1e-6;

// The periodic cycle of mean durations at constant E_W converges within a
// tolerance far below a sample's worth of current; the arc's decay (a
// factor e^{-T_arc/tau} ~ 0.01 per cycle) makes it converge in a few
// cycles.
constexpr double kCycleTolerance_A = 1e-9;
constexpr int kMaxCycles = 1000;

// The integral of a phase's quantity along the exact trajectory that starts
// at `current_A`, tabulated every kTableStep_s up to `duration_s`.
std::vector<double> TabulateIntegral(const CircuitModel& model, Phase phase,
                                     double e_w_V, double current_A,
                                     double duration_s,
                                     const CoupledTransferOptions& wire) {
  SwitchedPlant plant(model, phase, current_A);
  const auto n = static_cast<std::size_t>(std::ceil(duration_s / kTableStep_s));
  std::vector<double> table(n + 1, 0.0);
  double i0 = plant.current_A();
  for (std::size_t k = 1; k <= n; ++k) {
    plant.Advance(e_w_V, kTableStep_s);
    const double i1 = plant.current_A();
    const double increment =
        phase == Phase::kShortCircuit
            ? kTableStep_s * (i0 * i0 + i0 * i1 + i1 * i1) / 3.0
            : kTableStep_s * (wire.wire_feed_m_per_s -
                              wire.melting_m_per_A_s * 0.5 * (i0 + i1));
    table[k] = table[k - 1] + increment;
    i0 = i1;
  }
  return table;
}

double Interpolate(const std::vector<double>& table, double t_s) {
  const double position = t_s / kTableStep_s;
  const auto k = std::min(static_cast<std::size_t>(position), table.size() - 2);
  const double fraction = position - static_cast<double>(k);
  return table[k] + fraction * (table[k + 1] - table[k]);
}

// Mean and standard deviation of f(T) for T drawn from `law` (log-normal,
// clipped): the expectation over the law's normal variable z by the
// trapezoid rule over +/-10 standard deviations.
LogNormalLaw MomentsOf(const std::vector<double>& table,
                       const DurationLaw& law) {
  const double sigma2 = std::log1p((law.sd_s / law.mean_s) * (law.sd_s / law.mean_s));
  const double sigma = std::sqrt(sigma2);
  const double mu = std::log(law.mean_s) - 0.5 * sigma2;
  constexpr double kZMax = 10.0;
  constexpr int kNodes = 4000;
  const double dz = 2.0 * kZMax / kNodes;
  double m0 = 0, m1 = 0, m2 = 0;
  for (int j = 0; j <= kNodes; ++j) {
    const double z = -kZMax + j * dz;
    const double weight = (j == 0 || j == kNodes ? 0.5 : 1.0) *
                          std::exp(-0.5 * z * z);
    const double t = std::clamp(std::exp(mu + sigma * z), law.min_s, law.max_s);
    const double value = Interpolate(table, t);
    m0 += weight;
    m1 += weight * value;
    m2 += weight * value * value;
  }
  const double mean = m1 / m0;
  const double variance = std::max(0.0, m2 / m0 - mean * mean);
  return {mean, std::sqrt(variance)};
}

}  // namespace

CoupledTransferOptions CalibrateCoupledTransfer(
    const CircuitModel& model, double e_w_V,
    const RenewalTransferOptions& target, double wire_feed_m_per_s,
    double melting_m_per_A_s) {
  ValidateCircuitModel(model);
  target.Validate();
  if (!std::isfinite(e_w_V)) {
    throw std::invalid_argument("CalibrateCoupledTransfer: e_w_V = " +
                                std::to_string(e_w_V) + " is not finite");
  }
  CoupledTransferOptions options;
  options.wire_feed_m_per_s = wire_feed_m_per_s;
  options.melting_m_per_A_s = melting_m_per_A_s;
  options.min_short_circuit_s = target.short_circuit.min_s;
  options.max_short_circuit_s = target.short_circuit.max_s;
  options.min_arc_s = target.arc.min_s;
  options.max_arc_s = target.arc.max_s;
  options.Validate();

  // The nominal cycle: an arc and a short circuit of mean durations,
  // repeated until the current at re-ignition repeats.
  SwitchedPlant plant(model);
  double reignition_A =
      (e_w_V - model.arc.E_ac_V) / (model.known.RL_ohm + model.arc.R_arc_ohm);
  double onset_A = reignition_A;
  for (int cycle = 0;; ++cycle) {
    plant.Reset(Phase::kArc, reignition_A);
    plant.Advance(e_w_V, target.arc.mean_s);
    onset_A = plant.current_A();
    plant.SwitchTo(Phase::kShortCircuit);
    plant.Advance(e_w_V, target.short_circuit.mean_s);
    const double next = plant.current_A();
    const bool converged = std::abs(next - reignition_A) <= kCycleTolerance_A;
    reignition_A = next;
    if (converged) break;
    if (cycle == kMaxCycles) {
      throw std::invalid_argument(
          "CalibrateCoupledTransfer: the nominal cycle at E_W = " +
          std::to_string(e_w_V) + " V does not settle");
    }
  }

  const auto pinch = TabulateIntegral(model, Phase::kShortCircuit, e_w_V,
                                      onset_A, target.short_circuit.max_s,
                                      options);
  const auto gap = TabulateIntegral(model, Phase::kArc, e_w_V, reignition_A,
                                    target.arc.max_s, options);
  // G* = G(T) must be first reached at T: G must rise from its minimum
  // duration on and exceed everything it was before.
  const auto k_min = static_cast<std::size_t>(target.arc.min_s / kTableStep_s);
  const double before = *std::max_element(gap.begin(), gap.begin() + k_min);
  if (!(gap[k_min] > std::max(0.0, before) && gap[k_min + 1] > gap[k_min])) {
    std::ostringstream message;
    message << "CalibrateCoupledTransfer: at E_W = " << e_w_V
            << " V the gap integral is " << gap[k_min] << " m at the arc's "
            << "minimum duration " << target.arc.min_s << " s (it must be "
            << "positive and rising): k_melt = " << melting_m_per_A_s
            << " m/(A s) burns back too much against v_feed = "
            << wire_feed_m_per_s << " m/s";
    throw std::invalid_argument(message.str());
  }
  options.pinch_threshold_A2_s = MomentsOf(pinch, target.short_circuit);
  options.gap_m = MomentsOf(gap, target.arc);
  return options;
}

}  // namespace gmaw
