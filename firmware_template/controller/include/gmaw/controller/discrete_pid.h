#pragma once
// The discrete PID of one phase: the paper's standard form with a filtered
// derivative (INTERFACES.md, gains.json),
//
//   E_W(s) = Kp [ 1 + 1/(Ti s) + Td s / (1 + (Td/N) s) ] E(s),   e = i_ref - i
//
// discretised by the backward difference s = (1 - z^-1) / T at the sample
// time T = 1 / control_rate_Hz (every term, the same method):
//
//   P_k = Kp e_k
//   I_k = I_{k-1} + b_i e_k                      b_i = Kp T / Ti
//   D_k = a_d D_{k-1} + b_d (e_k - e_{k-1})      a_d = Td / (Td + N T)
//                                                b_d = Kp N a_d
//   v_k = P_k + I_k + D_k
//   E_W,k = min(max(v_k, E_min), E_max)
//
// that is, C(z) = Kp + b_i z / (z - 1) + b_d (z - 1) / (z - a_d) while the
// output is inside its limits.
//
// Why the backward difference: the derivative filter's pole a_d lies in
// [0, 1) for every N > 0 and T > 0, so it is stable and never rings
// (Tustin's pole (1 - N T / 2 Td) / (1 + N T / 2 Td) turns negative once
// N T > 2 Td); the coefficients are rational in the gains, so host and
// target compute them with the same IEEE double operations and get the
// same floats; and the integral already holds the newest error. Td = 0
// gives a_d = b_d = 0: a PI.
//
// Anti-windup by conditional integration: the integral is held
// (I_k = I_{k-1}) on a sample whose unclamped output v_k lies beyond a
// limit and whose error would push it further out (v_k > E_max with
// e_k > 0, or v_k < E_min with e_k < 0). So the integral never winds up
// while E_W sits at a limit, and a noise spike in P or D that saturates
// the output for one sample does not disturb it either.
//
// Bumpless transfer: Reset(E_W, e) sets the state that a PID at rest with
// output E_W and error e would have (I = E_W - Kp e, D = 0, e_{k-1} = e),
// so the next step continues from E_W without a jump in I or a
// derivative kick.
//
// Freestanding: float arithmetic only (the Cortex-M4F's single-precision
// FPU), no heap, exceptions or library calls. Build with -ffp-contract=off
// so that host and target round every operation the same way.

#include <cstdint>

namespace gmaw::controller {

// The coefficients one PID step uses (see the difference equations above).
struct PidCoefficients {
  float Kp = 0.0f;   // proportional gain, V/A
  float b_i = 0.0f;  // integral gain per sample, V/A: Kp T / Ti
  float a_d = 0.0f;  // derivative filter pole, dimensionless, in [0, 1)
  float b_d = 0.0f;  // derivative gain, V/A: Kp N Td / (Td + N T)
};

// The coefficients of Kp [1 + 1/(Ti s) + Td s/(1 + (Td/N) s)] sampled at
// T = sample_time_s by the backward difference. Computed in double and
// rounded once to float, so host and target (soft double on the
// Cortex-M4F) give the same bits. Preconditions (not checked here, there
// are no exceptions in firmware; the host checks them before calling):
// Kp, Ti_s, N, sample_time_s > 0 and Td_s >= 0, all finite.
constexpr PidCoefficients MakePidCoefficients(double Kp, double Ti_s,
                                              double Td_s, double N,
                                              double sample_time_s) {
  const double a_d = Td_s / (Td_s + N * sample_time_s);
  PidCoefficients c;
  c.Kp = static_cast<float>(Kp);
  c.b_i = static_cast<float>(Kp * sample_time_s / Ti_s);
  c.a_d = static_cast<float>(a_d);
  c.b_d = static_cast<float>(Kp * N * a_d);
  return c;
}

// True when x is neither NaN nor infinite (usable in static_assert).
constexpr bool IsFinite(float x) {
  return x == x && x - x == 0.0f;
}

// Coefficients a PID can run with: finite, Kp > 0, b_i > 0, b_d >= 0 and
// 0 <= a_d < 1 (a stable derivative filter).
constexpr bool PidCoefficientsAreValid(const PidCoefficients& c) {
  return IsFinite(c.Kp) && IsFinite(c.b_i) && IsFinite(c.a_d) &&
         IsFinite(c.b_d) && c.Kp > 0.0f && c.b_i > 0.0f && c.b_d >= 0.0f &&
         c.a_d >= 0.0f && c.a_d < 1.0f;
}

// One PID in the CMSIS-DSP manner: an instance with Init, Reset, Step.
class DiscretePid {
 public:
  // Coefficients and the E_W limits [e_w_min_V, e_w_max_V] (e_w_min_V <
  // e_w_max_V); the state is reset to rest at output e_w_min_V.
  void Init(const PidCoefficients& coefficients, float e_w_min_V,
            float e_w_max_V) {
    c_ = coefficients;
    e_w_min_V_ = e_w_min_V;
    e_w_max_V_ = e_w_max_V;
    Reset(e_w_min_V, 0.0f);
  }

  // Bumpless restart: the state of a PID at rest whose output is e_w_V
  // with error error_A (see above).
  void Reset(float e_w_V, float error_A) {
    integral_V_ = e_w_V - c_.Kp * error_A;
    derivative_V_ = 0.0f;
    previous_error_A_ = error_A;
  }

  // New coefficients, bumplessly (a gain schedule's change: gain_schedule.h).
  // The next step at the same error, e_k = e_k-1, would give
  //
  //   v_old = Kp_old e + I + b_i,old e + a_d,old D
  //   v_new = Kp_new e + I + b_i,new e + a_d,new D
  //
  // so the integral takes up the change of the proportional term at the
  // last error and of the derivative's decay of its state,
  //
  //   I += (Kp_old - Kp_new) e_k-1 + (a_d,old - a_d,new) D_k-1
  //
  // and the derivative state D (a voltage) is kept: the next output at the
  // same error then differs from the old coefficients' only by
  // (b_i,new - b_i,old) e_k-1 (and a rounding). No division, O(1).
  void SetCoefficients(const PidCoefficients& coefficients) {
    integral_V_ = integral_V_ + (c_.Kp - coefficients.Kp) * previous_error_A_ +
                  (c_.a_d - coefficients.a_d) * derivative_V_;
    c_ = coefficients;
  }

  // One sample: the error e_k = i_ref - i in amperes, E_W,k in volts.
  float Step(float error_A) {
    const float p = c_.Kp * error_A;
    derivative_V_ =
        c_.a_d * derivative_V_ + c_.b_d * (error_A - previous_error_A_);
    previous_error_A_ = error_A;
    const float integral = integral_V_ + c_.b_i * error_A;
    float v = p + integral + derivative_V_;
    const bool winding_up = (v > e_w_max_V_ && error_A > 0.0f) ||
                            (v < e_w_min_V_ && error_A < 0.0f);
    if (winding_up) {
      v = p + integral_V_ + derivative_V_;
    } else {
      integral_V_ = integral;
    }
    if (v > e_w_max_V_) return e_w_max_V_;
    if (!(v >= e_w_min_V_)) return e_w_min_V_;  // also a NaN: the low limit
    return v;
  }

  const PidCoefficients& coefficients() const { return c_; }
  float integral_V() const { return integral_V_; }
  float derivative_V() const { return derivative_V_; }

 private:
  PidCoefficients c_;
  float e_w_min_V_ = 0.0f;
  float e_w_max_V_ = 0.0f;
  float integral_V_ = 0.0f;
  float derivative_V_ = 0.0f;
  float previous_error_A_ = 0.0f;
};

}  // namespace gmaw::controller
