#include "gmaw/sim/excitation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gmaw {

namespace {

[[noreturn]] void Invalid(const std::string& message) {
  throw std::invalid_argument("excitation: " + message);
}

// SplitMix64: spreads a small seed over the register's bits.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// 0.443 / T_b is where the PRBS's sinc^2 spectrum is 3 dB down.
constexpr double kPrbsHalfPowerBandwidth = 0.443;

}  // namespace

const char* ExcitationKindName(ExcitationKind kind) {
  switch (kind) {
    case ExcitationKind::kConstant: return "constant";
    case ExcitationKind::kPrbs: return "prbs";
    case ExcitationKind::kMultisine: return "multisine";
  }
  return "?";
}

void ExcitationOptions::Validate() const {
  std::ostringstream values;
  values << "e_w_V = " << e_w_V << ", amplitude_V = " << amplitude_V
         << ", band [" << band_low_Hz << ", " << band_high_Hz
         << "] Hz, multisine_lines = " << multisine_lines;
  if (!(std::isfinite(e_w_V) && e_w_V >= 0)) {
    Invalid(values.str() + ": E_W must be finite and >= 0");
  }
  if (kind == ExcitationKind::kConstant) return;
  if (!(std::isfinite(amplitude_V) && amplitude_V > 0 && amplitude_V <= e_w_V)) {
    Invalid(values.str() +
            ": the amplitude must be > 0 and <= E_W (E_W cannot go below 0)");
  }
  if (!(std::isfinite(band_low_Hz) && std::isfinite(band_high_Hz) &&
        band_low_Hz > 0 && band_low_Hz < band_high_Hz)) {
    Invalid(values.str() + ": the band needs 0 < low < high");
  }
  if (kind == ExcitationKind::kMultisine && multisine_lines < 1) {
    Invalid(values.str() + ": a multisine needs at least one line");
  }
}

std::uint32_t MaximumLengthTaps(int order) {
  // Exponents of primitive trinomials and pentanomials (x^n + ... + 1),
  // orders 2 to 31.
  static constexpr int kTaps[32][4] = {
      {}, {}, {2, 1}, {3, 2}, {4, 3}, {5, 3}, {6, 5}, {7, 6},
      {8, 6, 5, 4}, {9, 5}, {10, 7}, {11, 9}, {12, 11, 10, 4},
      {13, 12, 11, 8}, {14, 13, 12, 2}, {15, 14}, {16, 15, 13, 4},
      {17, 14}, {18, 11}, {19, 18, 17, 14}, {20, 17}, {21, 19}, {22, 21},
      {23, 18}, {24, 23, 22, 17}, {25, 22}, {26, 6, 2, 1}, {27, 5, 2, 1},
      {28, 25}, {29, 27}, {30, 6, 4, 1}, {31, 28}};
  if (order < 2 || order > 31) {
    throw std::invalid_argument("MaximumLengthTaps: order " +
                                std::to_string(order) + " outside [2, 31]");
  }
  std::uint32_t mask = 0;
  for (const int exponent : kTaps[order]) {
    if (exponent > 0) mask |= 1u << (exponent - 1);
  }
  return mask;
}

Excitation::Excitation(const ExcitationOptions& options, double sample_rate_Hz,
                       std::uint64_t seed)
    : options_((options.Validate(), options)), sample_rate_Hz_(sample_rate_Hz) {
  if (!(std::isfinite(sample_rate_Hz) && sample_rate_Hz > 0)) {
    Invalid("sample rate " + std::to_string(sample_rate_Hz) + " Hz must be > 0");
  }
  if (options.kind == ExcitationKind::kConstant) return;
  if (!(options.band_high_Hz < 0.5 * sample_rate_Hz)) {
    Invalid("band_high_Hz = " + std::to_string(options.band_high_Hz) +
            " must be under the Nyquist frequency " +
            std::to_string(0.5 * sample_rate_Hz) + " Hz");
  }
  if (options.kind == ExcitationKind::kPrbs) {
    prbs_bit_samples_ = std::max(
        1, static_cast<int>(std::floor(kPrbsHalfPowerBandwidth * sample_rate_Hz /
                                       options.band_high_Hz)));
    const double bits_needed =
        sample_rate_Hz / (options.band_low_Hz * prbs_bit_samples_);
    prbs_order_ = 2;
    while (prbs_order_ < 31 && std::ldexp(1.0, prbs_order_) - 1 < bits_needed) {
      ++prbs_order_;
    }
    register_.taps = MaximumLengthTaps(prbs_order_);
    register_.mask = (1u << prbs_order_) - 1;
    register_.state = static_cast<std::uint32_t>(Mix(seed)) & register_.mask;
    if (register_.state == 0) register_.state = 1;
    prbs_initial_state_ = register_.state;
    return;
  }
  // Multisine.
  const double ratio = options.band_high_Hz / options.band_low_Hz;
  const int lines = options.multisine_lines;
  for (int j = 0; j < lines; ++j) {
    const double exponent = lines == 1 ? 0.0 : static_cast<double>(j) / (lines - 1);
    const int m = static_cast<int>(std::lround(std::pow(ratio, exponent)));
    if (harmonics_.empty() || m != harmonics_.back()) harmonics_.push_back(m);
  }
  const auto n = static_cast<double>(harmonics_.size());
  for (std::size_t j = 1; j <= harmonics_.size(); ++j) {
    const auto jd = static_cast<double>(j);
    phases_.push_back(-std::numbers::pi * jd * (jd - 1) / n);
  }
  const auto period = static_cast<std::uint64_t>(
      std::ceil(sample_rate_Hz / options.band_low_Hz));
  double peak = 0;
  for (std::uint64_t k = 0; k < period; ++k) {
    peak = std::max(peak, std::abs(MultisineAt(static_cast<double>(k) / sample_rate_Hz)));
  }
  multisine_scale_ = options.amplitude_V / peak;
}

double Excitation::MultisineAt(double t_s) const {
  double sum = 0;
  const double w0 = 2.0 * std::numbers::pi * options_.band_low_Hz;
  for (std::size_t j = 0; j < harmonics_.size(); ++j) {
    sum += std::sin(w0 * harmonics_[j] * t_s + phases_[j]);
  }
  return sum;
}

int Excitation::NextPrbsBit() { return register_.Step() != 0 ? 1 : -1; }

double Excitation::Next_V() {
  const std::uint64_t k = k_++;
  switch (options_.kind) {
    case ExcitationKind::kConstant:
      return options_.e_w_V;
    case ExcitationKind::kPrbs:
      if (k % static_cast<std::uint64_t>(prbs_bit_samples_) == 0) {
        bit_ = NextPrbsBit();
      }
      return options_.e_w_V + options_.amplitude_V * bit_;
    case ExcitationKind::kMultisine:
      return options_.e_w_V +
             multisine_scale_ * MultisineAt(static_cast<double>(k) / sample_rate_Hz_);
  }
  return options_.e_w_V;
}

}  // namespace gmaw
