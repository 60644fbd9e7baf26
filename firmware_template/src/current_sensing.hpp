#pragma once
// The two measurements of each control period, taken at the same instant
// by ADC1 and ADC2 in dual injected simultaneous mode (RM0090 13.9.1):
//   I_W   on PA0 = ADC123_IN0, converted by ADC1 (the master)
//   U_arc on PA1 = ADC123_IN1, converted by ADC2
// ADC1's injected group starts on TIM1_TRGO (the PWM's update, in the
// middle of the ON pulse, power_stage.hpp); its JEOC interrupt is the
// control interrupt. ADCCLK = 84 MHz / 4 = 21 MHz, 15 sampling cycles
// plus 12 conversion cycles: 1.3 us from trigger to interrupt.

#include <cstdint>

namespace gmaw::fw {

// Clocks the ADCs and PA0/PA1, configures the pair, enables the control
// interrupt in the NVIC at the highest priority and powers the ADCs on.
// Call before StartPwm, so that the ADCs are stable (tSTAB = 3 us) before
// the first trigger.
void StartCurrentSensing();

struct AdcPair {
  std::uint32_t i_w_counts;
  std::uint32_t u_arc_counts;
};

// In the control interrupt: clears JEOC and reads both results.
AdcPair TakeConversions();

// The control interrupt held off (NVIC, the ADC's line only) and let
// through again: around the main loop's copy of new gains into the
// control path. A trigger meanwhile stays pending and is taken at once
// when unmasked, so a step is delayed by the copy at most.
void MaskControlInterrupt();
void UnmaskControlInterrupt();

}  // namespace gmaw::fw
