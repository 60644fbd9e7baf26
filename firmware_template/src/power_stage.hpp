#pragma once
// TIM1 channel 1 on PA8 (AF1) switches the source: E_W = E_full x duty.
//
// Centre-aligned mode 1 counts 0 -> ARR -> 0, one PWM period per 2 ARR
// timer clocks; PWM mode 1 drives OC1 high while CNT < CCR1, so the ON
// pulse is centred on the counter's underflow and the duty is CCR1 / ARR.
// With the repetition counter at 1 (and an update generated before the
// counter starts, RM0090 17.3.3) the update event comes once per period,
// at the underflow: that is TRGO, which starts the ADC pair in the middle
// of the ON pulse, where the current equals its period average. CCR1 is
// preloaded, so the duty computed from conversion k takes effect at the
// next underflow: exactly the one-sample computation delay the design
// assumed (spec.json computation_delay_samples = 1).

#include <cstdint>

#include "clock.hpp"

namespace gmaw::fw {

// The forward converter's transformer must reset every period: its duty
// never exceeds one half, whatever the design or the machine file asks
// for (a machine.json with a higher duty limit is another power stage).
inline constexpr float kHardwareMaxDuty = 0.5f;

inline constexpr unsigned kPwmPin = 8;  // PA8 = TIM1_CH1

// TIM1's ARR for a PWM rate: the whole number of timer clocks nearest to
// half its period (45 kHz: 1866.7, ARR 1867, PWM at 44 992 Hz).
constexpr std::uint32_t PwmHalfPeriodCounts(std::uint32_t pwm_rate_Hz) {
  return (kTim1ClockFrequency_Hz + pwm_rate_Hz) / (2 * pwm_rate_Hz);
}
// Whether that ARR fits the 16-bit register and times the rate within
// 0.5 % (machine.json's limit: |2 ARR rate - clock| <= clock / 200).
constexpr bool PwmRateIsTimed(std::uint32_t pwm_rate_Hz) {
  if (pwm_rate_Hz == 0) return false;
  const std::uint64_t arr = PwmHalfPeriodCounts(pwm_rate_Hz);
  const std::uint64_t period = 2 * arr * pwm_rate_Hz;
  const std::uint64_t error =
      period > kTim1ClockFrequency_Hz ? period - kTim1ClockFrequency_Hz : kTim1ClockFrequency_Hz - period;
  return arr >= 2 && arr <= 0xFFFF && 200 * error <= kTim1ClockFrequency_Hz;
}
// TIM1's repetition counter for one update event (the ADC's trigger, so
// one control step) every `periods_per_step` PWM periods: centre-aligned,
// the counter under- and overflows once each per period, and an update
// is generated when RCR + 1 of them have passed (RM0090 17.3.3).
constexpr std::uint32_t RepetitionCount(std::uint32_t periods_per_step) {
  return 2 * periods_per_step - 1;
}

// Clocks TIM1 and PA8, configures the PWM at duty 0 with TRGO on update
// every `periods_per_step` periods, enables the output (MOE) and starts
// the counter.
void StartPwm(std::uint32_t half_period_counts, std::uint32_t periods_per_step);

// The duty for the next period (CCR1, preloaded).
void SetPwmCompare(std::uint32_t compare);

}  // namespace gmaw::fw
