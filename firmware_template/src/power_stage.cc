#include "power_stage.hpp"

#include "stm32f407_registers.hpp"

namespace gmaw::fw {
namespace {
constexpr std::uint32_t kAlternateTim1 = 1;  // AF1 (datasheet DS8626 table 9)
constexpr std::uint32_t kCentreAlignedMode1 = 0x1u << 5;  // CR1 CMS[6:5]
}  // namespace

void StartPwm(std::uint32_t half_period_counts, std::uint32_t periods_per_step) {
  Rcc().AHB1ENR = Rcc().AHB1ENR | rcc::kAhb1GpioA;
  Rcc().APB2ENR = Rcc().APB2ENR | rcc::kApb2Tim1;
  DataSyncBarrier();  // the clock must be on before the first register write

  GpioRegisters& gpio = GpioA();
  gpio.BSRR = 1u << (kPwmPin + 16);
  gpio.OSPEEDR = gpio.OSPEEDR | (gpio::kSpeedVeryHigh << (2 * kPwmPin));
  gpio.AFR[1] = (gpio.AFR[1] & ~(0xFu << (4 * (kPwmPin - 8)))) |
                (kAlternateTim1 << (4 * (kPwmPin - 8)));
  gpio.MODER = (gpio.MODER & ~(0x3u << (2 * kPwmPin))) | (gpio::kModeAlternate << (2 * kPwmPin));

  AdvancedTimerRegisters& tim = Tim1();
  tim.CR1 = kCentreAlignedMode1 | tim::kCr1AutoReloadPreload;
  tim.CR2 = tim::kCr2MasterModeUpdate;
  tim.PSC = 0;
  tim.ARR = half_period_counts;
  tim.RCR = RepetitionCount(periods_per_step);
  tim.CCMR1 = tim::kCcmr1Oc1Pwm1 | tim::kCcmr1Oc1Preload;
  tim.CCR1 = 0;
  tim.CCER = tim::kCcerCc1Enable;
  tim.EGR = tim::kEgrUpdate;  // loads ARR, RCR and CCR1 before counting
  tim.BDTR = tim::kBdtrOffStateIdle | tim::kBdtrMainOutputEnable;
  tim.CR1 = tim.CR1 | tim::kCr1Enable;
}

void SetPwmCompare(std::uint32_t compare) { Tim1().CCR1 = compare; }

}  // namespace gmaw::fw
