#pragma once
// When the phases switch: the metal transfer of short-circuit GMAW, as a
// model that any simulation loop (open loop in gmaw-sim, closed loop in
// gmaw-design) drives step by step and that reports the exact instant,
// inside a step, at which a phase ends.
//
// Two models:
//
// renewal (default): each phase's duration is drawn when the phase begins,
//   independently of everything else, from a log-normal law with the given
//   mean and standard deviation, clipped to [min, max]. Defaults are the
//   paper's open-loop robot test (table 9): arc 8.7 +/- 2.4 ms, short
//   circuit 2.5 +/- 0.6 ms. The current has no effect on the switching.
//
// coupled: the current drives the transfer, with the self-regulation of
//   constant-voltage GMAW.
//   - A short circuit (the liquid bridge between wire and pool) ends when
//     its electromagnetic pinch has acted long enough: when
//         P(t) = integral_{t_sc}^{t} i^2 dt      [A^2 s]
//     reaches a threshold P* drawn per droplet (log-normal). More current
//     pinches the bridge off sooner.
//   - An arc ends when the wire, fed at the constant speed v_feed and
//     melted back at k_melt i, has closed the gap to the pool: when
//         G(t) = integral_{t_ea}^{t} (v_feed - k_melt i) dt   [m]
//     reaches a gap G* drawn per droplet (log-normal). More current melts
//     more wire and lengthens the arc, less current shortens it. Above the
//     current i = v_feed / k_melt the wire burns back faster than it is
//     fed and the gap never closes: the arc then ends at max_arc_s, which
//     stands for globular transfer (a drop that grows until it falls).
//   - Neither phase ends before its minimum duration (the bridge needs
//     time to form, the arc to re-ignite), nor lasts longer than its
//     maximum (a stubbing wire, a globular drop).
//   Calibration (CalibrateCoupledTransfer): v_feed is the wire feed of the
//   paper's open-loop test (5.4 m/min, table 9); k_melt puts the balance
//   current v_feed / k_melt at 250 A, so that short-circuit transfer holds
//   up to E_W of about 37 V with the paper's arc parameters and turns
//   globular above; the laws of P* and G* are those of P and G along the
//   nominal open-loop cycle at E_W = 21.1 V (data/model-paper.json) taken
//   at durations drawn from the renewal laws, moment-matched to log-normal
//   laws. At that operating point the coupled durations then have the
//   renewal laws' means and standard deviations (tests/
//   metal_transfer_test.cc checks it on a long simulation).
//   Limits: a zero-dimensional caricature of the physics; no droplet mass,
//   no arc-length-dependent arc voltage (R_arc and E_ac stay the model's),
//   no spatter or incomplete transfers, no wire stick-out heating (the
//   melting is proportional to the current in the arc only), and the
//   calibration holds at one operating point: far from it the durations
//   follow the physics of the caricature, not of a measured process.
//
// The incremental interface: the loop calls BeginPhase at a switching
// instant, then Advance once per step with the current at the step's end
// (the current is taken as linear over a step: with the plant's time
// constants of 1.7 ms and more and steps of 10 to 20 us, the integrals
// are within 1e-5 relative of those of the exact trajectory). When Advance
// returns an instant, the phase is over at that instant: the loop advances
// its plant to it exactly, switches (SwitchedPlant::SwitchTo), and calls
// BeginPhase for the next phase at that same instant, then finishes its
// step.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "gmaw/model/circuit_model.h"
#include "gmaw/core/random.h"

namespace gmaw {

// A positive variable's log-normal law, by the mean and standard deviation
// of the variable itself (Random::LogNormal).
struct LogNormalLaw {
  double mean = 1.0;
  double sd = 0.0;

  // Throws std::invalid_argument naming `name` and the values unless
  // mean > 0 and sd >= 0, both finite.
  void Validate(std::string_view name) const;
  double Draw(Random& random) const;
};

// A phase duration: log-normal (mean_s, sd_s) clipped to [min_s, max_s].
struct DurationLaw {
  double mean_s = 1e-3;
  double sd_s = 0.0;
  double min_s = 0.0;
  double max_s = 1.0;

  // Throws std::invalid_argument naming `name` and the values unless
  // mean_s > 0, sd_s >= 0 and 0 <= min_s < max_s, all finite.
  void Validate(std::string_view name) const;
  double Draw(Random& random) const;
};

struct RenewalTransferOptions {
  // The paper's open-loop robot test (table 9). The clips lie over four
  // standard deviations of the logarithm away, so they leave the
  // statistics as they are and only rule out absurd phases.
  DurationLaw arc{8.7e-3, 2.4e-3, 2.0e-3, 40e-3};
  DurationLaw short_circuit{2.5e-3, 0.6e-3, 0.5e-3, 10e-3};

  void Validate() const;
};

struct CoupledTransferOptions {
  double wire_feed_m_per_s = 0.09;       // v_feed: 5.4 m/min (table 9)
  double melting_m_per_A_s = 0.09 / 250;  // k_melt: balance at 250 A
  // Calibrated at E_W = 21.1 V on data/model-paper.json (see above):
  // CalibrateCoupledTransfer(paper model, 21.1, RenewalTransferOptions{},
  // 0.09, 0.09 / 250), rounded to three significant figures.
  LogNormalLaw pinch_threshold_A2_s{131.0, 66.2};
  LogNormalLaw gap_m{3.46e-4, 1.30e-4};
  double min_short_circuit_s = 0.5e-3;
  double max_short_circuit_s = 10e-3;  // a stubbing wire
  double min_arc_s = 2.0e-3;
  double max_arc_s = 40e-3;            // globular transfer

  void Validate() const;
};

// CoupledTransferOptions whose laws of P* and G* give, at the open-loop
// operating point `e_w_V` of `model`, the phase durations of `target`
// (see the calibration above). Throws std::invalid_argument if the nominal
// cycle's gap integral does not become positive within target.arc.min_s
// (k_melt too large for that operating point).
CoupledTransferOptions CalibrateCoupledTransfer(
    const CircuitModel& model, double e_w_V,
    const RenewalTransferOptions& target, double wire_feed_m_per_s,
    double melting_m_per_A_s);

enum class TransferModel { kRenewal, kCoupled };
// "renewal" / "coupled".
const char* TransferModelName(TransferModel model);

struct MetalTransferOptions {
  TransferModel model = TransferModel::kRenewal;
  RenewalTransferOptions renewal;
  CoupledTransferOptions coupled;

  void Validate() const;  // the chosen model's options
};

// One metal-transfer model driven by a simulation loop (see above). Times
// are absolute, in seconds, on the loop's clock.
class MetalTransfer {
 public:
  virtual ~MetalTransfer() = default;

  // Begins `phase` at the switching instant `t_s`, the current then being
  // `current_A`; draws what will end the phase.
  virtual void BeginPhase(Phase phase, double t_s, double current_A) = 0;

  // The current went linearly from its value at the previous call (or at
  // BeginPhase) to `current_A` at `t_s`. Returns the instant in
  // (previous t, t_s] at which the phase ended, or nothing if it goes on.
  // After an instant is returned, the next call must be BeginPhase.
  // Throws std::logic_error if called without a phase begun, or if t_s
  // goes backwards.
  virtual std::optional<double> Advance(double t_s, double current_A) = 0;

  Phase phase() const { return phase_; }
  double phase_start_s() const { return phase_start_s_; }
  bool phase_active() const { return active_; }

 protected:
  Phase phase_ = Phase::kArc;
  double phase_start_s_ = 0.0;
  double last_t_s_ = 0.0;
  double last_current_A_ = 0.0;
  bool active_ = false;

  void Begin(Phase phase, double t_s, double current_A);
  void CheckAdvance(double t_s) const;
};

// The renewal model: durations drawn at BeginPhase.
class RenewalTransfer final : public MetalTransfer {
 public:
  RenewalTransfer(const RenewalTransferOptions& options, std::uint64_t seed);

  void BeginPhase(Phase phase, double t_s, double current_A) override;
  std::optional<double> Advance(double t_s, double current_A) override;

  // The instant the present phase will end.
  double phase_end_s() const { return phase_end_s_; }

 private:
  RenewalTransferOptions options_;
  Random random_;
  double phase_end_s_ = 0.0;
};

// The coupled model: pinch threshold and gap drawn at BeginPhase, their
// integrals accumulated by Advance.
class CoupledTransfer final : public MetalTransfer {
 public:
  CoupledTransfer(const CoupledTransferOptions& options, std::uint64_t seed);

  void BeginPhase(Phase phase, double t_s, double current_A) override;
  std::optional<double> Advance(double t_s, double current_A) override;

  // The drawn P* (short circuit, A^2 s) or G* (arc, m) of the present
  // phase, and the integral P or G reached so far.
  double threshold() const { return threshold_; }
  double integral() const { return integral_; }

 private:
  // The first instant in (t0, t1] at or after the phase's minimum duration
  // where the integral reaches the threshold, along the linear current.
  std::optional<double> Crossing(double t0, double i0, double t1,
                                 double i1) const;
  double IntegralOverStep(double i0, double i1, double h) const;

  CoupledTransferOptions options_;
  Random random_;
  double threshold_ = 0.0;
  double integral_ = 0.0;
};

// The model named by options.model, its draws seeded by `seed`.
std::unique_ptr<MetalTransfer> MakeMetalTransfer(
    const MetalTransferOptions& options, std::uint64_t seed);

}  // namespace gmaw
