#pragma once
// The acquisition system between the weld and its log: it samples the weld
// current i and the joint voltage u_arc at a fixed rate, adds the noise of
// the transducers and of the source's switching, and quantises each to the
// codes of an ADC with a finite, saturating full scale. E_W is logged as
// commanded: it is the controller's own number, not a measurement.
//
// For each sample k at t_k = k / rate_Hz:
//
//   i_w[k]   = Q_I( i(t_k)     + n_I[k] ),   n_I ~ N(0, current_noise_sd_A^2)
//   u_arc[k] = Q_U( u_arc(t_k) + n_U[k] ),   n_U ~ N(0, voltage_noise_sd_V^2)
//   e_w[k]   = E_W[k]
//
// Q is a bipolar ADC of `adc_bits` bits over [-FS, FS): LSB = 2 FS / 2^bits,
// Q(x) = LSB round(x / LSB) clamped to the codes [-2^(bits-1),
// 2^(bits-1) - 1]; a clamped sample is saturated (the reader flags flat
// tops at full scale, weld_log.h). adc_bits = 0 is an ideal converter: no
// quantisation, no saturation.
//
// Defaults, and why:
// - 12 bits: the STM32F407's ADC, which the paper's source samples with.
// - Current full scale +/-1024 A (LSB 0.5 A): a Hall-effect transducer of
//   the 500-A class reads to about twice its nominal current, and the
//   paper's source supplies up to 500 A with short-circuit peaks above it.
// - Voltage full scale +/-128 V (LSB 62.5 mV): above the open-circuit
//   voltage of welding sources (up to about 80 V), so only a fault
//   saturates.
//   Both full scales are powers of two, so every code is a short decimal.
// - Current noise 2 A rms: a Hall transducer's own noise (about 0.1 % of
//   its range) plus the inverter's switching ripple left after the
//   anti-alias filter, about 1 % of a 200-A weld.
// - Voltage noise 0.25 V rms: the arc's own fluctuations and the pick-up
//   on the sensing leads between torch and work clamp.
// The noise is white and Gaussian, drawn by the ziggurat method on
// gmaw::Random's engine (the same on every machine, and fast enough for
// tens of millions of samples per second); the two channels draw from one
// stream, current first.

#include <cstdint>

#include <nlohmann/json.hpp>

#include "gmaw/core/random.h"

namespace gmaw {

struct AcquisitionOptions {
  double rate_Hz = 50000;              // the paper's 50 kHz experiment
  double current_noise_sd_A = 2.0;
  double voltage_noise_sd_V = 0.25;
  int adc_bits = 12;                   // 0: ideal converter
  double current_full_scale_A = 1024;  // reads [-FS, FS)
  double voltage_full_scale_V = 128;

  // Throws std::invalid_argument naming the value unless rate_Hz > 0, the
  // noise levels >= 0, 0 <= adc_bits <= 24 and the full scales > 0, all
  // finite.
  void Validate() const;
  double sample_time_s() const { return 1.0 / rate_Hz; }
  // The instant of sample k: k / rate_Hz (not a running sum, so that the
  // logged times carry no accumulated rounding).
  double SampleTime_s(std::uint64_t k) const {
    return static_cast<double>(k) / rate_Hz;
  }
};

// The options as a truth file records them: { "rate_Hz", "current_noise_sd_A",
// "voltage_noise_sd_V", "adc_bits", "current_full_scale_A",
// "voltage_full_scale_V" }.
nlohmann::ordered_json AcquisitionToJson(const AcquisitionOptions& a);

struct AcquiredSample {
  double e_w_V = 0;
  double i_w_A = 0;
  double u_arc_V = 0;
  bool current_saturated = false;
  bool voltage_saturated = false;
};

// An ADC channel: Q above.
class AdcChannel {
 public:
  // bits = 0: ideal. Throws std::invalid_argument on bits outside
  // [0, 24] or a full scale that is not finite and positive.
  AdcChannel(int bits, double full_scale);

  // The converted value of x; sets *saturated (if given) when clamped.
  double Convert(double x, bool* saturated = nullptr) const;
  double lsb() const { return lsb_; }
  double min_value() const { return min_code_ * lsb_; }
  double max_value() const { return max_code_ * lsb_; }

 private:
  bool ideal_;
  double lsb_ = 0;
  double min_code_ = 0;
  double max_code_ = 0;
};

// The acquisition of one log, sample by sample, in time order.
class Acquisition {
 public:
  Acquisition(const AcquisitionOptions& options, std::uint64_t seed);

  // The logged sample of the true current `current_A` and joint voltage
  // `joint_voltage_V` at one sampling instant, E_W being `e_w_V`.
  AcquiredSample Sample(double e_w_V, double current_A,
                        double joint_voltage_V);

  const AcquisitionOptions& options() const { return options_; }

 private:
  AcquisitionOptions options_;
  AdcChannel current_adc_;
  AdcChannel voltage_adc_;
  Random random_;
};

}  // namespace gmaw
