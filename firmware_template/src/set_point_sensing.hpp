#pragma once
// The operator's potentiometer on ADC1's regular group (machine.json's
// set_point_input: the channel and its pin, generated/gain_table.hpp's
// kSetPointAdcChannel, kSetPointGpioPort, kSetPointGpioPin), converted by
// software start from the main loop while the injected group keeps
// converting I_W and U_arc on TIM1's trigger (current_sensing.hpp). An
// injected trigger interrupts a regular conversion, which then starts
// again (RM0090 13.3.9), so the control samples are never delayed; the
// regular conversion's 56 sampling plus 12 conversion cycles (3.2 us at
// 21 MHz) fit between two injected ones up to a 200 kHz control rate.

#include <cstdint>

namespace gmaw::fw {

// Clocks the pin's GPIO port, puts the pin in analog mode and sets the
// channel as ADC1's one regular conversion. Call after
// StartCurrentSensing (ADC1 powered on, its sample times written).
void StartSetPointSensing(std::uint32_t channel, std::uint32_t gpio_port, std::uint32_t gpio_pin);

// Starts one conversion (SWSTART).
void StartSetPointConversion();

// True once the conversion started last has ended (EOC).
bool SetPointConversionDone();

// The counts of the conversion that ended; clears EOC.
std::uint32_t TakeSetPointConversion();

}  // namespace gmaw::fw
