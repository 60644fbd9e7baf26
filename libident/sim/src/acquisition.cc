#include "gmaw/sim/acquisition.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "gmaw/core/random.h"

namespace gmaw {

nlohmann::ordered_json AcquisitionToJson(const AcquisitionOptions& a) {
  return {{"rate_Hz", a.rate_Hz},
          {"current_noise_sd_A", a.current_noise_sd_A},
          {"voltage_noise_sd_V", a.voltage_noise_sd_V},
          {"adc_bits", a.adc_bits},
          {"current_full_scale_A", a.current_full_scale_A},
          {"voltage_full_scale_V", a.voltage_full_scale_V}};
}

namespace {

void Require(bool ok, const char* name, double value, const char* condition) {
  if (!ok) {
    std::ostringstream message;
    message << "acquisition: " << name << " = " << value << " must be "
            << condition;
    throw std::invalid_argument(message.str());
  }
}

constexpr int kMaxAdcBits = 24;

const ZigguratNormal& Normal() {
  static const ZigguratNormal normal;
  return normal;
}

}  // namespace

void AcquisitionOptions::Validate() const {
  Require(std::isfinite(rate_Hz) && rate_Hz > 0, "rate_Hz", rate_Hz,
          "finite and > 0");
  Require(std::isfinite(current_noise_sd_A) && current_noise_sd_A >= 0,
          "current_noise_sd_A", current_noise_sd_A, "finite and >= 0");
  Require(std::isfinite(voltage_noise_sd_V) && voltage_noise_sd_V >= 0,
          "voltage_noise_sd_V", voltage_noise_sd_V, "finite and >= 0");
  Require(adc_bits >= 0 && adc_bits <= kMaxAdcBits, "adc_bits", adc_bits,
          "in [0, 24]");
  Require(std::isfinite(current_full_scale_A) && current_full_scale_A > 0,
          "current_full_scale_A", current_full_scale_A, "finite and > 0");
  Require(std::isfinite(voltage_full_scale_V) && voltage_full_scale_V > 0,
          "voltage_full_scale_V", voltage_full_scale_V, "finite and > 0");
}

AdcChannel::AdcChannel(int bits, double full_scale) : ideal_(bits == 0) {
  Require(bits >= 0 && bits <= kMaxAdcBits, "adc_bits", bits, "in [0, 24]");
  Require(std::isfinite(full_scale) && full_scale > 0, "full scale",
          full_scale, "finite and > 0");
  if (ideal_) return;
  const double codes = std::ldexp(1.0, bits);
  lsb_ = 2.0 * full_scale / codes;
  min_code_ = -codes / 2;
  max_code_ = codes / 2 - 1;
}

double AdcChannel::Convert(double x, bool* saturated) const {
  if (saturated != nullptr) *saturated = false;
  if (ideal_) return x;
  double code = std::nearbyint(x / lsb_);
  if (code < min_code_ || code > max_code_) {
    code = code < min_code_ ? min_code_ : max_code_;
    if (saturated != nullptr) *saturated = true;
  }
  return code * lsb_ + 0.0;  // + 0.0: a code of -0 is logged as 0
}

Acquisition::Acquisition(const AcquisitionOptions& options, std::uint64_t seed)
    : options_((options.Validate(), options)),
      current_adc_(options.adc_bits, options.current_full_scale_A),
      voltage_adc_(options.adc_bits, options.voltage_full_scale_V),
      random_(seed) {}

AcquiredSample Acquisition::Sample(double e_w_V, double current_A,
                                   double joint_voltage_V) {
  AcquiredSample sample;
  sample.e_w_V = e_w_V;
  const ZigguratNormal& normal = Normal();
  const double n_i = options_.current_noise_sd_A * normal(random_);
  const double n_u = options_.voltage_noise_sd_V * normal(random_);
  sample.i_w_A = current_adc_.Convert(current_A + n_i, &sample.current_saturated);
  sample.u_arc_V =
      voltage_adc_.Convert(joint_voltage_V + n_u, &sample.voltage_saturated);
  return sample;
}

}  // namespace gmaw
