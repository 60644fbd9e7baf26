#pragma once
// The STM32F407 and Cortex-M4 registers this firmware touches, written
// from the reference manual RM0090 (rev. 19) and the Cortex-M4 generic
// user guide, with no vendor header. Each block is a struct laid out at
// its base address; offsets are checked at compile time against the
// manual's register maps so a missing reserved word cannot shift them.
//
// Only the fields the firmware uses are named; every other bit is left as
// the manual says (reset value, or read-modify-write).

#include <cstddef>
#include <cstdint>

namespace gmaw::fw {

using Reg = volatile std::uint32_t;

// ---- RCC, RM0090 section 7.3 (base 0x4002 3800) ----------------------
struct RccRegisters {
  Reg CR;          // 0x00
  Reg PLLCFGR;     // 0x04
  Reg CFGR;        // 0x08
  Reg CIR;         // 0x0C
  Reg AHB1RSTR;    // 0x10
  Reg AHB2RSTR;    // 0x14
  Reg AHB3RSTR;    // 0x18
  Reg reserved0;   // 0x1C
  Reg APB1RSTR;    // 0x20
  Reg APB2RSTR;    // 0x24
  Reg reserved1[2];
  Reg AHB1ENR;     // 0x30
  Reg AHB2ENR;     // 0x34
  Reg AHB3ENR;     // 0x38
  Reg reserved2;
  Reg APB1ENR;     // 0x40
  Reg APB2ENR;     // 0x44
  Reg reserved3[2];
  Reg AHB1LPENR;   // 0x50
  Reg AHB2LPENR;   // 0x54
  Reg AHB3LPENR;   // 0x58
  Reg reserved4;
  Reg APB1LPENR;   // 0x60
  Reg APB2LPENR;   // 0x64
  Reg reserved5[2];
  Reg BDCR;        // 0x70
  Reg CSR;         // 0x74
};
static_assert(offsetof(RccRegisters, AHB1ENR) == 0x30);
static_assert(offsetof(RccRegisters, APB2ENR) == 0x44);
static_assert(offsetof(RccRegisters, CSR) == 0x74);

namespace rcc {
inline constexpr std::uint32_t kCrHseOn = 1u << 16;
inline constexpr std::uint32_t kCrHseReady = 1u << 17;
inline constexpr std::uint32_t kCrPllOn = 1u << 24;
inline constexpr std::uint32_t kCrPllReady = 1u << 25;
// PLLCFGR fields: PLLM[5:0], PLLN[14:6], PLLP[17:16] (00 = /2), PLLSRC
// bit 22 (1 = HSE), PLLQ[27:24].
inline constexpr std::uint32_t kPllcfgrFieldsMask =
    0x3Fu | (0x1FFu << 6) | (0x3u << 16) | (1u << 22) | (0xFu << 24);
inline constexpr std::uint32_t PllConfig(std::uint32_t m, std::uint32_t n,
                                         std::uint32_t p, std::uint32_t q) {
  return m | (n << 6) | (((p / 2) - 1) << 16) | (1u << 22) | (q << 24);
}
// CFGR: SW[1:0] and SWS[3:2] (10 = PLL), HPRE[7:4] (0xxx = /1), PPRE1
// [12:10] (101 = /4), PPRE2[15:13] (100 = /2).
inline constexpr std::uint32_t kCfgrSwMask = 0x3u;
inline constexpr std::uint32_t kCfgrSwPll = 0x2u;
inline constexpr std::uint32_t kCfgrSwsMask = 0x3u << 2;
inline constexpr std::uint32_t kCfgrSwsPll = 0x2u << 2;
inline constexpr std::uint32_t kCfgrPrescalerMask = (0xFu << 4) | (0x7u << 10) | (0x7u << 13);
inline constexpr std::uint32_t kCfgrAhbDiv1Apb1Div4Apb2Div2 = (0x5u << 10) | (0x4u << 13);
inline constexpr std::uint32_t kAhb1GpioA = 1u << 0;
// AHB1ENR: GPIOxEN at bit x (A = 0, B = 1, C = 2, ...).
inline constexpr std::uint32_t Ahb1Gpio(std::uint32_t port) { return 1u << port; }
inline constexpr std::uint32_t kApb1Pwr = 1u << 28;
inline constexpr std::uint32_t kApb2Tim1 = 1u << 0;
inline constexpr std::uint32_t kApb2Adc1 = 1u << 8;
inline constexpr std::uint32_t kApb2Adc2 = 1u << 9;
// CSR: reset flags, cleared together by RMVF.
inline constexpr std::uint32_t kCsrRemoveFlags = 1u << 24;
inline constexpr std::uint32_t kCsrIwdgReset = 1u << 29;
}  // namespace rcc

// ---- FLASH interface, RM0090 section 3.9 (base 0x4002 3C00) ----------
struct FlashRegisters {
  Reg ACR;      // 0x00
  Reg KEYR;     // 0x04
  Reg OPTKEYR;  // 0x08
  Reg SR;       // 0x0C
  Reg CR;       // 0x10
  Reg OPTCR;    // 0x14
};

namespace flash {
// ACR: LATENCY[2:0] wait states, PRFTEN bit 8, ICEN bit 9, DCEN bit 10.
// RM0090 table 10: at 2.7-3.6 V, 150 MHz < HCLK <= 168 MHz needs 5 WS.
inline constexpr std::uint32_t kAcrLatencyMask = 0x7u;
inline constexpr std::uint32_t kAcrLatency5WaitStates = 5u;
inline constexpr std::uint32_t kAcrPrefetch = 1u << 8;
inline constexpr std::uint32_t kAcrInstructionCache = 1u << 9;
inline constexpr std::uint32_t kAcrDataCache = 1u << 10;
}  // namespace flash

// ---- PWR, RM0090 section 5.4 (base 0x4000 7000) ----------------------
struct PwrRegisters {
  Reg CR;   // 0x00
  Reg CSR;  // 0x04
};

namespace pwr {
// VOS (bit 14) = 1: regulator scale 1, needed above 144 MHz.
inline constexpr std::uint32_t kCrVoltageScale1 = 1u << 14;
}  // namespace pwr

// ---- GPIO, RM0090 section 8.4 (port A at 0x4002 0000) ----------------
struct GpioRegisters {
  Reg MODER;    // 0x00: 2 bits per pin, 00 in, 01 out, 10 alternate, 11 analog
  Reg OTYPER;   // 0x04
  Reg OSPEEDR;  // 0x08
  Reg PUPDR;    // 0x0C
  Reg IDR;      // 0x10
  Reg ODR;      // 0x14
  Reg BSRR;     // 0x18: bits 31:16 reset the pin
  Reg LCKR;     // 0x1C
  Reg AFR[2];   // 0x20 AFRL (pins 0-7), 0x24 AFRH (pins 8-15): 4 bits per pin
};
static_assert(offsetof(GpioRegisters, AFR) == 0x20);

namespace gpio {
inline constexpr std::uint32_t kModeOutput = 0x1u;
inline constexpr std::uint32_t kModeAlternate = 0x2u;
inline constexpr std::uint32_t kModeAnalog = 0x3u;
inline constexpr std::uint32_t kSpeedVeryHigh = 0x3u;
}  // namespace gpio

// ---- TIM1 (advanced-control timer), RM0090 section 17.4 --------------
// (base 0x4001 0000, on APB2)
struct AdvancedTimerRegisters {
  Reg CR1;    // 0x00
  Reg CR2;    // 0x04
  Reg SMCR;   // 0x08
  Reg DIER;   // 0x0C
  Reg SR;     // 0x10
  Reg EGR;    // 0x14
  Reg CCMR1;  // 0x18
  Reg CCMR2;  // 0x1C
  Reg CCER;   // 0x20
  Reg CNT;    // 0x24
  Reg PSC;    // 0x28
  Reg ARR;    // 0x2C
  Reg RCR;    // 0x30
  Reg CCR1;   // 0x34
  Reg CCR2;   // 0x38
  Reg CCR3;   // 0x3C
  Reg CCR4;   // 0x40
  Reg BDTR;   // 0x44
  Reg DCR;    // 0x48
  Reg DMAR;   // 0x4C
};
static_assert(offsetof(AdvancedTimerRegisters, CCR1) == 0x34);
static_assert(offsetof(AdvancedTimerRegisters, BDTR) == 0x44);

namespace tim {
inline constexpr std::uint32_t kCr1Enable = 1u << 0;
inline constexpr std::uint32_t kCr1AutoReloadPreload = 1u << 7;
// CR2: MMS[6:4] = 010, the update event is TRGO (the ADC's trigger);
// OIS1 bit 8 = 0, OC1 idles low when MOE is cleared.
inline constexpr std::uint32_t kCr2MasterModeUpdate = 0x2u << 4;
// CCMR1: OC1M[6:4] = 110 PWM mode 1 (high while CNT < CCR1), OC1PE
// bit 3 preloads CCR1 so a new duty takes effect at the next update.
inline constexpr std::uint32_t kCcmr1Oc1Pwm1 = 0x6u << 4;
inline constexpr std::uint32_t kCcmr1Oc1Preload = 1u << 3;
inline constexpr std::uint32_t kCcerCc1Enable = 1u << 0;
inline constexpr std::uint32_t kEgrUpdate = 1u << 0;
// BDTR: MOE bit 15 gates every output; OSSI bit 10 keeps the outputs
// driven at their idle level (low) rather than released when MOE = 0.
inline constexpr std::uint32_t kBdtrMainOutputEnable = 1u << 15;
inline constexpr std::uint32_t kBdtrOffStateIdle = 1u << 10;
}  // namespace tim

// ---- ADC, RM0090 section 13.13 (ADC1 0x4001 2000, ADC2 0x4001 2100,
// common registers 0x4001 2300) ----------------------------------------
struct AdcRegisters {
  Reg SR;       // 0x00
  Reg CR1;      // 0x04
  Reg CR2;      // 0x08
  Reg SMPR1;    // 0x0C: channels 10-18
  Reg SMPR2;    // 0x10: channels 0-9, 3 bits each
  Reg JOFR[4];  // 0x14
  Reg HTR;      // 0x24
  Reg LTR;      // 0x28
  Reg SQR1;     // 0x2C
  Reg SQR2;     // 0x30
  Reg SQR3;     // 0x34
  Reg JSQR;     // 0x38
  Reg JDR[4];   // 0x3C
  Reg DR;       // 0x4C
};
static_assert(offsetof(AdcRegisters, JSQR) == 0x38);
static_assert(offsetof(AdcRegisters, JDR) == 0x3C);
static_assert(offsetof(AdcRegisters, DR) == 0x4C);

struct AdcCommonRegisters {
  Reg CSR;  // 0x00
  Reg CCR;  // 0x04
  Reg CDR;  // 0x08
};

namespace adc {
inline constexpr std::uint32_t kSrInjectedEndOfConversion = 1u << 2;  // JEOC
inline constexpr std::uint32_t kCr1InjectedInterrupt = 1u << 7;       // JEOCIE
inline constexpr std::uint32_t kCr2On = 1u << 0;                      // ADON
// JEXTSEL[19:16] = 0001: TIM1_TRGO; JEXTEN[21:20] = 01: rising edge.
inline constexpr std::uint32_t kCr2InjectedTriggerTim1Trgo = 0x1u << 16;
inline constexpr std::uint32_t kCr2InjectedTriggerRising = 0x1u << 20;
// JSQR with JL = 0 (one conversion) converts the channel in JSQ4[19:15]
// and leaves its result in JDR1.
inline constexpr std::uint32_t JsqrSingle(std::uint32_t channel) {
  return channel << 15;
}
// SMPR2 sample time of channel 0-9: 3 bits at 3*channel; 001 = 15 cycles.
inline constexpr std::uint32_t Smpr2(std::uint32_t channel, std::uint32_t code) {
  return code << (3 * channel);
}
inline constexpr std::uint32_t kSample15Cycles = 0x1u;
inline constexpr std::uint32_t kSample56Cycles = 0x3u;
// SMPR1 sample time of channel 10-18: 3 bits at 3*(channel - 10).
inline constexpr std::uint32_t Smpr1(std::uint32_t channel, std::uint32_t code) {
  return code << (3 * (channel - 10));
}
// The regular group, converted by software start (the set-point input):
// SR.EOC (bit 1) is set at the end of the conversion and cleared by
// reading DR; CR2.SWSTART (bit 30) starts it once ADON = 1; SQR1.L[23:20]
// = 0 is one conversion, of the channel in SQR3.SQ1[4:0].
inline constexpr std::uint32_t kSrEndOfConversion = 1u << 1;  // EOC
inline constexpr std::uint32_t kCr2SoftwareStart = 1u << 30;  // SWSTART
inline constexpr std::uint32_t kSqr1LengthMask = 0xFu << 20;
inline constexpr std::uint32_t kSqr3FirstMask = 0x1Fu;
// CCR: ADCPRE[17:16] = 01, ADCCLK = PCLK2/4 = 21 MHz (at most 36 MHz);
// MULTI[4:0] = 00101, dual injected simultaneous mode: ADC1 and ADC2
// sample I_W and U_arc at the same instant.
inline constexpr std::uint32_t kCcrPrescalerDiv4 = 0x1u << 16;
inline constexpr std::uint32_t kCcrDualInjectedSimultaneous = 0x05u;
}  // namespace adc

// ---- IWDG, RM0090 section 19.4 (base 0x4000 3000) --------------------
struct IwdgRegisters {
  Reg KR;   // 0x00
  Reg PR;   // 0x04
  Reg RLR;  // 0x08
  Reg SR;   // 0x0C: PVU bit 0, RVU bit 1 (update in progress)
};

namespace iwdg {
inline constexpr std::uint32_t kKeyUnlock = 0x5555u;
inline constexpr std::uint32_t kKeyReload = 0xAAAAu;
inline constexpr std::uint32_t kKeyStart = 0xCCCCu;
inline constexpr std::uint32_t kSrUpdating = 0x3u;
}  // namespace iwdg

// ---- Cortex-M4 system control (ARMv7-M ARM, Cortex-M4 user guide) ----
struct SysTickRegisters {
  Reg CSR;    // 0xE000E010: ENABLE bit 0, TICKINT bit 1, CLKSOURCE bit 2
  Reg RVR;    // 0xE000E014: 24-bit reload
  Reg CVR;    // 0xE000E018: 24-bit down-counter
  Reg CALIB;  // 0xE000E01C
};

namespace systick {
inline constexpr std::uint32_t kCsrEnable = 1u << 0;
inline constexpr std::uint32_t kCsrProcessorClock = 1u << 2;
inline constexpr std::uint32_t kMaxReload = 0x00FFFFFFu;
}  // namespace systick

struct ScbRegisters {
  Reg CPUID;    // 0xE000ED00
  Reg ICSR;     // 0xE000ED04
  Reg VTOR;     // 0xE000ED08
  Reg AIRCR;    // 0xE000ED0C
  Reg SCR;      // 0xE000ED10
  Reg CCR;      // 0xE000ED14
  Reg SHPR[3];  // 0xE000ED18
  Reg SHCSR;    // 0xE000ED24
  Reg CFSR;     // 0xE000ED28
  Reg HFSR;     // 0xE000ED2C
  Reg DFSR;     // 0xE000ED30
  Reg MMFAR;    // 0xE000ED34
  Reg BFAR;     // 0xE000ED38
  Reg AFSR;     // 0xE000ED3C
  Reg PFR[2];   // 0xE000ED40
  Reg DFR;
  Reg ADR;
  Reg MMFR[4];
  Reg ISAR[5];
  Reg reserved[5];
  Reg CPACR;    // 0xE000ED88
};
static_assert(offsetof(ScbRegisters, SHCSR) == 0x24);
static_assert(offsetof(ScbRegisters, CPACR) == 0x88);

namespace scb {
// CPACR: CP10 and CP11 (bits 23:20) full access enable the FPU.
inline constexpr std::uint32_t kCpacrFpuFullAccess = 0xFu << 20;
// SHCSR: MemManage, BusFault and UsageFault get their own handlers
// instead of escalating to HardFault (all lead to the safe state).
inline constexpr std::uint32_t kShcsrFaultsEnabled = (1u << 16) | (1u << 17) | (1u << 18);
// CCR: DIV_0_TRP bit 4, an integer division by zero faults.
inline constexpr std::uint32_t kCcrDivideByZeroTrap = 1u << 4;
}  // namespace scb

struct NvicRegisters {
  Reg ISER[8];       // 0xE000E100
  Reg reserved0[24];
  Reg ICER[8];       // 0xE000E180
  Reg reserved1[24];
  Reg ISPR[8];       // 0xE000E200
  Reg reserved2[24];
  Reg ICPR[8];       // 0xE000E280
  Reg reserved3[24];
  Reg IABR[8];       // 0xE000E300
  Reg reserved4[56];
  volatile std::uint8_t IPR[240];  // 0xE000E400: priority in bits 7:4
};
static_assert(offsetof(NvicRegisters, ICER) == 0x80);
static_assert(offsetof(NvicRegisters, IPR) == 0x300);

// STM32F407 interrupt numbers (RM0090 table 61).
namespace irq {
inline constexpr unsigned kAdc = 18;    // ADC1, ADC2 and ADC3 global
inline constexpr unsigned kCount = 82;  // 0..81 (FPU)
}  // namespace irq

// The blocks at their addresses. Functions rather than constants because
// a reinterpret_cast of an address is not a constant expression.
inline RccRegisters& Rcc() { return *reinterpret_cast<RccRegisters*>(0x40023800u); }
inline FlashRegisters& Flash() { return *reinterpret_cast<FlashRegisters*>(0x40023C00u); }
inline PwrRegisters& Pwr() { return *reinterpret_cast<PwrRegisters*>(0x40007000u); }
inline GpioRegisters& GpioA() { return *reinterpret_cast<GpioRegisters*>(0x40020000u); }
// Port A, B, C, ... at 0x4002 0000 + 0x400 x port (RM0090 table 1).
inline GpioRegisters& GpioPort(std::uint32_t port) {
  return *reinterpret_cast<GpioRegisters*>(0x40020000u + 0x400u * port);
}
inline AdvancedTimerRegisters& Tim1() {
  return *reinterpret_cast<AdvancedTimerRegisters*>(0x40010000u);
}
inline AdcRegisters& Adc1() { return *reinterpret_cast<AdcRegisters*>(0x40012000u); }
inline AdcRegisters& Adc2() { return *reinterpret_cast<AdcRegisters*>(0x40012100u); }
inline AdcCommonRegisters& AdcCommon() {
  return *reinterpret_cast<AdcCommonRegisters*>(0x40012300u);
}
inline IwdgRegisters& Iwdg() { return *reinterpret_cast<IwdgRegisters*>(0x40003000u); }
inline SysTickRegisters& SysTick() {
  return *reinterpret_cast<SysTickRegisters*>(0xE000E010u);
}
inline ScbRegisters& Scb() { return *reinterpret_cast<ScbRegisters*>(0xE000ED00u); }
inline NvicRegisters& Nvic() { return *reinterpret_cast<NvicRegisters*>(0xE000E100u); }

inline void DataSyncBarrier() { asm volatile("dsb 0xF" ::: "memory"); }
inline void InstructionSyncBarrier() { asm volatile("isb 0xF" ::: "memory"); }
inline void DisableInterrupts() { asm volatile("cpsid i" ::: "memory"); }

inline void NvicDisable(unsigned irq_number) {
  Nvic().ICER[irq_number / 32] = 1u << (irq_number % 32);
}
inline void WaitForInterrupt() { asm volatile("wfi"); }

inline void NvicEnable(unsigned irq_number, std::uint8_t priority) {
  Nvic().IPR[irq_number] = static_cast<std::uint8_t>(priority << 4);
  Nvic().ISER[irq_number / 32] = 1u << (irq_number % 32);
}

}  // namespace gmaw::fw
