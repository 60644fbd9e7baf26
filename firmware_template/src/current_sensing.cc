#include "current_sensing.hpp"

#include "stm32f407_registers.hpp"

namespace gmaw::fw {
namespace {
constexpr std::uint32_t kCurrentChannel = 0;  // PA0
constexpr std::uint32_t kVoltageChannel = 1;  // PA1
constexpr std::uint8_t kControlPriority = 0;  // nothing may delay the duty
}  // namespace

void StartCurrentSensing() {
  Rcc().AHB1ENR = Rcc().AHB1ENR | rcc::kAhb1GpioA;
  Rcc().APB2ENR = Rcc().APB2ENR | rcc::kApb2Adc1 | rcc::kApb2Adc2;
  DataSyncBarrier();

  GpioRegisters& gpio = GpioA();
  gpio.MODER = gpio.MODER | (gpio::kModeAnalog << (2 * kCurrentChannel)) |
               (gpio::kModeAnalog << (2 * kVoltageChannel));

  AdcCommon().CCR = adc::kCcrPrescalerDiv4 | adc::kCcrDualInjectedSimultaneous;

  AdcRegisters& master = Adc1();
  master.SMPR2 = adc::Smpr2(kCurrentChannel, adc::kSample15Cycles);
  master.JSQR = adc::JsqrSingle(kCurrentChannel);
  master.CR1 = adc::kCr1InjectedInterrupt;
  master.CR2 = adc::kCr2InjectedTriggerTim1Trgo | adc::kCr2InjectedTriggerRising;

  // The slave's trigger comes from the master: its own stays disabled.
  AdcRegisters& slave = Adc2();
  slave.SMPR2 = adc::Smpr2(kVoltageChannel, adc::kSample15Cycles);
  slave.JSQR = adc::JsqrSingle(kVoltageChannel);

  NvicEnable(irq::kAdc, kControlPriority);
  slave.CR2 = slave.CR2 | adc::kCr2On;
  master.CR2 = master.CR2 | adc::kCr2On;
}

void MaskControlInterrupt() {
  NvicDisable(irq::kAdc);
  // The write must have taken effect before the copy begins.
  DataSyncBarrier();
  InstructionSyncBarrier();
}

void UnmaskControlInterrupt() {
  DataSyncBarrier();  // the copy is complete before the interrupt can run
  NvicEnable(irq::kAdc, kControlPriority);
}

AdcPair TakeConversions() {
  Adc1().SR = ~adc::kSrInjectedEndOfConversion;  // rc_w0: zeros clear
  return {Adc1().JDR[0], Adc2().JDR[0]};
}

}  // namespace gmaw::fw
