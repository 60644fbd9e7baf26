#pragma once
// The paper's online phase detector ("Switching"): a short circuit begins
// when the joint voltage falls below a threshold (14.4 V) while the
// current's gradient is significantly positive; the arc is back when the
// gradient turns negative.
//
// The gradient is the measured current differentiated through a
// first-order low-pass of time constant tau, g(s) = s / (1 + tau s) i(s),
// discretised like the PID by the backward difference s = (1 - z^-1)/T:
//
//   g_k = a_g g_{k-1} + b_g (i_k - i_{k-1})     a_g = tau / (tau + T)
//                                               b_g = 1 / (tau + T)  [1/s]
//
// Decisions at sample k, with U_th the threshold, G_sc > 0 and G_arc <= 0:
//
//   arc -> short circuit:  u_arc,k < U_th   and  g_k > G_sc
//   short circuit -> arc:  u_arc,k >= U_th  and  g_k < G_arc
//
// The second rule also asks for the voltage back above the threshold,
// which the paper leaves implicit: inside a short circuit u_arc stays a
// few volts (R_1 i + v_c), so a noisy gradient dipping below G_arc cannot
// end it; at re-ignition u_arc jumps to E_ac + R_arc i, far above U_th.
//
// The gradient rule needs the current to fall at re-ignition, which holds
// only while the short-circuit loop is slow against the arc's arrival: a
// fast loop (or an inverter whose output lags) keeps the current up and
// the gradient does not turn. So the voltage alone also ends a short
// circuit, and two limits guard against a phase that is never left:
//
//   short circuit -> arc:  u_arc >= U_th for N_U consecutive samples
//                          (N_U = reignition_voltage_samples; 0: off)
//
// and the same holds the other way: a fast arc loop (or a slow converter)
// holds the current at the start of a short circuit, so the gradient does
// not rise to G_sc and the short circuit would run on the arc's gains
// (seen on a physical process with a 50 us converter lag: onsets entered
// 3.4 ms late). So the voltage alone also begins one:
//
//   arc -> short circuit:  u_arc < U_th for N_S consecutive samples
//                          (N_S = short_circuit_voltage_samples; 0: off)
//
// (in the arc u_arc = E_ac + R_arc i, some volts above U_th; in a short
// circuit R_1 i + v_c, a few volts: N_S samples below the threshold are a
// bridge, not the arc's noise).
//   trip:  i_k > I_trip (trip_current_A; 0: off), or a short circuit
//          longer than N_sc samples (max_short_circuit_samples; 0: off)
//
// A trip is latched until Reset: the controller then holds E_W at its
// lower limit (duty 0, the source off) and the firmware reads tripped()
// to enter its safe state. Defaults: N_U = 3 (30 us at 100 kHz, longer
// than a spike of the arc's voltage noise and far shorter than the
// gradient's delay on a fast loop); N_sc = 2000 (20 ms at 100 kHz: the
// paper's short circuits last 2.5 +/- 0.6 ms, one that lasts eight times
// that is a stub of the wire in the pool or a missed re-ignition);
// N_S = 3 (as N_U); I_trip = 800 A (above the paper's short-circuit peaks of about 500 A,
// below the current ADC's 1024 A full scale, where the current is no
// longer measured).

#include <cstdint>

namespace gmaw::controller {

enum class ControlPhase : std::uint8_t { kArc = 0, kShortCircuit = 1 };

struct PhaseDetectorConfig {
  float u_arc_threshold_V = 14.4f;     // U_th
  float gradient_a = 0.0f;             // a_g = tau / (tau + T), in [0, 1)
  float gradient_b_per_s = 0.0f;       // b_g = 1 / (tau + T), 1/s
  float short_circuit_gradient_A_per_s = 0.0f;  // G_sc > 0
  float arc_gradient_A_per_s = 0.0f;            // G_arc <= 0
  std::uint32_t reignition_voltage_samples = 3;   // N_U, 0: off
  std::uint32_t short_circuit_voltage_samples = 3;  // N_S, 0: off
  std::uint32_t max_short_circuit_samples = 2000; // N_sc, 0: off
  float trip_current_A = 800.0f;                  // I_trip, 0: off
};

// a_g and b_g of the gradient filter with time constant tau = filter_time_s
// (>= 0) at the sample time T = sample_time_s (> 0), in double, rounded
// once to float.
constexpr void SetGradientFilter(PhaseDetectorConfig& config,
                                 double filter_time_s, double sample_time_s) {
  config.gradient_a =
      static_cast<float>(filter_time_s / (filter_time_s + sample_time_s));
  config.gradient_b_per_s =
      static_cast<float>(1.0 / (filter_time_s + sample_time_s));
}

class PhaseDetector {
 public:
  void Init(const PhaseDetectorConfig& config) {
    config_ = config;
    Reset(ControlPhase::kArc, 0.0f);
  }

  // Starts in `phase` with the current `i_w_A` and a zero gradient.
  // Clears a trip.
  void Reset(ControlPhase phase, float i_w_A) {
    phase_ = phase;
    previous_current_A_ = i_w_A;
    gradient_A_per_s_ = 0.0f;
    above_samples_ = 0;
    below_samples_ = 0;
    short_circuit_samples_ = 0;
    tripped_ = false;
  }

  // One sample of the measured current and joint voltage. Returns true
  // when the phase changed at this sample.
  bool Step(float i_w_A, float u_arc_V) {
    gradient_A_per_s_ =
        config_.gradient_a * gradient_A_per_s_ +
        config_.gradient_b_per_s * (i_w_A - previous_current_A_);
    previous_current_A_ = i_w_A;
    // A NaN current (a broken conversion) trips too.
    if (config_.trip_current_A > 0.0f && !(i_w_A <= config_.trip_current_A)) {
      tripped_ = true;
    }
    const bool below = u_arc_V < config_.u_arc_threshold_V;
    above_samples_ = below ? 0u : above_samples_ + 1u;
    below_samples_ = below ? below_samples_ + 1u : 0u;
    if (phase_ == ControlPhase::kArc) {
      if (below &&
          (gradient_A_per_s_ > config_.short_circuit_gradient_A_per_s ||
           (config_.short_circuit_voltage_samples > 0 &&
            below_samples_ >= config_.short_circuit_voltage_samples))) {
        phase_ = ControlPhase::kShortCircuit;
        short_circuit_samples_ = 0;
        return true;
      }
      return false;
    }
    if (!below && (gradient_A_per_s_ < config_.arc_gradient_A_per_s ||
                   (config_.reignition_voltage_samples > 0 &&
                    above_samples_ >= config_.reignition_voltage_samples))) {
      phase_ = ControlPhase::kArc;
      return true;
    }
    ++short_circuit_samples_;
    if (config_.max_short_circuit_samples > 0 &&
        short_circuit_samples_ > config_.max_short_circuit_samples) {
      tripped_ = true;
    }
    return false;
  }

  ControlPhase phase() const { return phase_; }
  // Latched by an overcurrent or an overlong short circuit until Reset.
  bool tripped() const { return tripped_; }
  float gradient_A_per_s() const { return gradient_A_per_s_; }

 private:
  PhaseDetectorConfig config_;
  ControlPhase phase_ = ControlPhase::kArc;
  float previous_current_A_ = 0.0f;
  float gradient_A_per_s_ = 0.0f;
  std::uint32_t above_samples_ = 0;          // consecutive u_arc >= U_th
  std::uint32_t below_samples_ = 0;          // consecutive u_arc < U_th
  std::uint32_t short_circuit_samples_ = 0;  // since the onset was detected
  bool tripped_ = false;
};

}  // namespace gmaw::controller
