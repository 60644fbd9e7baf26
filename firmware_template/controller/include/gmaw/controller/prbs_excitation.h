#pragma once
// The identification experiment's source voltage, as the firmware's
// excitation build applies it and gmaw-sim simulates it (its "prbs"
// excitation, gmaw/sim/excitation.h): a maximum-length pseudo-random
// binary sequence around the operating point E_0,
//
//   b_j  = +1 if f_j = 1, -1 if f_j = 0,  f_j = parity(r_j & taps)
//   r_j+1 = ((r_j << 1) | f_j) & (2^n - 1)            (n the order)
//   E_W,k = E_0 + A b_j   for k in [j n_b, (j + 1) n_b)  (n_b the clock)
//
// for k < the experiment's length; after it E_W = 0 (the power stage
// off). The two levels E_0 + A and E_0 - A are given as floats, rounded
// once from the host's doubles, so that the firmware's E_W equals the
// host's to the bit.
//
// Freestanding: integer and float operations only, no library calls (the
// parity is folded by hand, not __builtin_parity, which is a libgcc call
// on the Cortex-M4).

#include <cstdint>

namespace gmaw::controller {

// The maximum-length shift register of order n in [2, 31].
struct PrbsRegister {
  std::uint32_t state = 1;  // never 0
  std::uint32_t taps = 0;   // bit j-1 for x^j
  std::uint32_t mask = 0;   // 2^n - 1

  static constexpr std::uint32_t Parity(std::uint32_t x) {
    x ^= x >> 16;
    x ^= x >> 8;
    x ^= x >> 4;
    x ^= x >> 2;
    x ^= x >> 1;
    return x & 1u;
  }
  // The next bit f_j (1 or 0); the register moves on.
  constexpr std::uint32_t Step() {
    const std::uint32_t feedback = Parity(state & taps);
    state = ((state << 1) | feedback) & mask;
    return feedback;
  }
};

struct PrbsExcitationConfig {
  std::uint32_t order = 0;          // n; 0: no excitation
  std::uint32_t taps = 0;
  std::uint32_t initial_state = 1;
  std::uint32_t bit_samples = 1;    // n_b, control periods per bit
  std::uint32_t length_samples = 0; // control periods of the experiment
  float e_w_high_V = 0.0f;          // E_0 + A
  float e_w_low_V = 0.0f;           // E_0 - A
};

// Valid when it describes an experiment: 2 <= n <= 31, a nonzero state
// within the register, n_b >= 1, a length, and 0 <= E_0 - A < E_0 + A.
constexpr bool PrbsExcitationConfigIsValid(const PrbsExcitationConfig& c) {
  return c.order >= 2 && c.order <= 31 && c.initial_state != 0 &&
         (c.initial_state >> c.order) == 0 && c.taps != 0 && (c.taps >> c.order) == 0 &&
         c.bit_samples >= 1 && c.length_samples >= 1 && c.e_w_low_V >= 0.0f &&
         c.e_w_low_V < c.e_w_high_V;
}

class PrbsExcitation {
 public:
  void Init(const PrbsExcitationConfig& config) {
    config_ = config;
    register_.state = config.initial_state;
    register_.taps = config.taps;
    register_.mask = config.order >= 32 ? 0xffffffffu : (1u << config.order) - 1u;
    k_ = 0;
    bit_in_ = 0;
    level_V_ = config.e_w_low_V;
  }

  // E_W for the next control period.
  float Next_V() {
    if (k_ >= config_.length_samples) return 0.0f;
    if (bit_in_ == 0) level_V_ = register_.Step() != 0 ? config_.e_w_high_V : config_.e_w_low_V;
    bit_in_ = bit_in_ + 1 == config_.bit_samples ? 0 : bit_in_ + 1;
    ++k_;
    return level_V_;
  }

  bool finished() const { return k_ >= config_.length_samples; }
  std::uint32_t samples() const { return k_; }

 private:
  PrbsExcitationConfig config_;
  PrbsRegister register_;
  std::uint32_t k_ = 0;
  std::uint32_t bit_in_ = 0;
  float level_V_ = 0.0f;
};

}  // namespace gmaw::controller
