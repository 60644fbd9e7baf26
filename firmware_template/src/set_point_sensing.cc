#include "set_point_sensing.hpp"

#include "stm32f407_registers.hpp"

namespace gmaw::fw {
namespace {
constexpr std::uint32_t kStabilisationLoops = 1000;  // each a few cycles
}  // namespace

void StartSetPointSensing(std::uint32_t channel, std::uint32_t gpio_port, std::uint32_t gpio_pin) {
  Rcc().AHB1ENR = Rcc().AHB1ENR | rcc::Ahb1Gpio(gpio_port);
  DataSyncBarrier();
  GpioRegisters& gpio = GpioPort(gpio_port);
  gpio.MODER = gpio.MODER | (gpio::kModeAnalog << (2 * gpio_pin));

  AdcRegisters& adc1 = Adc1();
  if (channel < 10) {
    adc1.SMPR2 = adc1.SMPR2 | adc::Smpr2(channel, adc::kSample56Cycles);
  } else {
    adc1.SMPR1 = adc1.SMPR1 | adc::Smpr1(channel, adc::kSample56Cycles);
  }
  adc1.SQR1 = adc1.SQR1 & ~adc::kSqr1LengthMask;  // one conversion
  adc1.SQR3 = (adc1.SQR3 & ~adc::kSqr3FirstMask) | channel;
  // tSTAB (3 us) after StartCurrentSensing's ADON before the first
  // conversion: well over 504 cycles at 168 MHz.
  volatile std::uint32_t wait = 0;
  while (wait < kStabilisationLoops) wait = wait + 1;
}

void StartSetPointConversion() { Adc1().CR2 = Adc1().CR2 | adc::kCr2SoftwareStart; }

bool SetPointConversionDone() { return (Adc1().SR & adc::kSrEndOfConversion) != 0; }

std::uint32_t TakeSetPointConversion() { return Adc1().DR & 0xFFFu; }

}  // namespace gmaw::fw
