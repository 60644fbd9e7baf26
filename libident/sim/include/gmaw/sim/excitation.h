#pragma once
// The source voltage E_W applied during an open-loop experiment: constant
// (the paper's identification test at 21.1 V), or an identification
// excitation around the operating point, so that an experiment can be
// designed whose data make every parameter identifiable (a constant E_W
// excites the short circuit's slow pole, near -97 rad/s with C = 2 F, only
// through the phase switching).
//
// E_W is held over each sampling interval [t_k, t_k+1) (zero-order hold,
// as the source's PWM holds its duty), so the plant is advanced exactly.
//
//   constant:  E_W[k] = E_0
//   prbs:      E_W[k] = E_0 + A b[k],  b = +/-1 from a maximum-length
//              linear feedback shift register of n bits, each bit held
//              n_b samples:  n_b = max(1, floor(0.443 f_s / f_hi)) (the
//              PRBS spectrum, sinc^2(f n_b / f_s), is 3 dB down at
//              0.443 f_s / n_b), and n the least order with a period
//              (2^n - 1) n_b / f_s >= 1 / f_lo, so the spectrum's lines
//              are no further apart than f_lo.
//   multisine: E_W[k] = E_0 + A s(t_k) / max|s|,
//              s(t) = sum_j sin(2 pi m_j f_lo t + phi_j), with the
//              harmonics m_j of f_lo spaced logarithmically over
//              [f_lo, f_hi] (duplicates removed) and Schroeder's phases
//              phi_j = -pi j (j - 1) / n_lines for a low crest factor;
//              max|s| is taken over one period on the sampling grid, so
//              the peak deviation is exactly A.
// E_0 = e_w_V, A = amplitude_V, [f_lo, f_hi] = [band_low_Hz, band_high_Hz].

#include <cstdint>
#include <string_view>
#include <vector>

#include "gmaw/controller/prbs_excitation.h"

namespace gmaw {

enum class ExcitationKind { kConstant, kPrbs, kMultisine };
// "constant" / "prbs" / "multisine".
const char* ExcitationKindName(ExcitationKind kind);

struct ExcitationOptions {
  ExcitationKind kind = ExcitationKind::kConstant;
  double e_w_V = 21.1;        // E_0: the paper's open-loop operating point
  // +/-2 V: about 10 % of E_0, enough to move the current by some 20 A in
  // the arc (1/(R_L + R_arc) = 9.6 A/V) without leaving the
  // short-circuit transfer mode.
  double amplitude_V = 2.0;
  // 20 Hz to 5 kHz: from the short circuit's pole pair (-97 +/- 23j
  // rad/s, 16 Hz, with the paper's C = 2 F) past the arc's pole
  // ((R_L + R_arc) / (2 pi L) = 92 Hz) up to the 400 Hz and more that a
  // 2.5 ms short circuit lets through, and well under the 25 kHz Nyquist
  // frequency of a 50 kHz log.
  double band_low_Hz = 20;
  double band_high_Hz = 5000;
  int multisine_lines = 24;

  // Throws std::invalid_argument naming the values unless E_0 >= 0 is
  // finite, and, for prbs and multisine, 0 < A <= E_0 (E_W cannot go
  // below zero: the duty cycle cannot), 0 < f_lo < f_hi, and
  // multisine_lines >= 1.
  void Validate() const;
};

// The E_W sequence of one experiment, sample by sample.
class Excitation {
 public:
  // The LFSR's initial state comes from `seed` (never zero); the constant
  // and the multisine do not depend on it. Throws std::invalid_argument
  // if f_hi is not under the Nyquist frequency sample_rate_Hz / 2.
  Excitation(const ExcitationOptions& options, double sample_rate_Hz,
             std::uint64_t seed);

  // E_W over [t_k, t_k+1) for k = 0, 1, 2, ... in order.
  double Next_V();

  const ExcitationOptions& options() const { return options_; }
  // The PRBS's register order n and bit length n_b in samples (0 unless
  // prbs).
  int prbs_order() const { return prbs_order_; }
  int prbs_bit_samples() const { return prbs_bit_samples_; }
  // The register's taps and its state before the first bit (the
  // firmware's excitation build starts from the same: prbs_excitation.h).
  std::uint32_t prbs_taps() const { return register_.taps; }
  std::uint32_t prbs_initial_state() const { return prbs_initial_state_; }
  // The multisine's harmonics m_j of band_low_Hz (empty unless multisine).
  const std::vector<int>& multisine_harmonics() const { return harmonics_; }

 private:
  double MultisineAt(double t_s) const;
  int NextPrbsBit();

  ExcitationOptions options_;
  double sample_rate_Hz_;
  std::uint64_t k_ = 0;
  // PRBS
  int prbs_order_ = 0;
  int prbs_bit_samples_ = 0;
  controller::PrbsRegister register_;  // the firmware's own register
  std::uint32_t prbs_initial_state_ = 0;
  int bit_ = 1;
  // Multisine
  std::vector<int> harmonics_;
  std::vector<double> phases_;
  double multisine_scale_ = 0;
};

// The feedback taps (bit mask, bit j-1 for x^j) of a maximum-length LFSR
// of order n in [2, 31].
std::uint32_t MaximumLengthTaps(int order);

}  // namespace gmaw
