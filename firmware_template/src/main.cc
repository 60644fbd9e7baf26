// The welding power source's current-control firmware for the STM32F407:
// the switched PID of the paper, with the gains gmaw-codegen wrote into
// generated/gain_table.hpp, run once per control period (one or more PWM
// periods, as the machine's gain table says) in the ADC's
// conversion-complete interrupt.
//
//   TIM1 update (middle of the ON pulse) -> ADC1+ADC2 sample I_W, U_arc
//   -> JEOC interrupt -> ControlPath::Step -> TIM1 CCR1 (next period)
//
// A scheduled build (gain_table::kScheduled) also reads the operator's
// set-point in the main loop, every kSetPointReadingPeriods control
// periods (ADC1's regular conversion, software start), filters it and,
// when the set-point in use changes, interpolates the schedule's gains
// there and hands them to the control path, the control interrupt masked
// for the copy only (set_point_input.hpp).

#include <cstdint>

#include "board_config.hpp"
#include "clock.hpp"
#include "control_path.hpp"
#include "current_sensing.hpp"
#include "generated/gain_table.hpp"
#include "power_stage.hpp"
#include "safe_state.hpp"
#include "set_point_input.hpp"
#include "set_point_sensing.hpp"
#include "stm32f407_registers.hpp"
#include "watchdog.hpp"

namespace gmaw::fw {
namespace {

constexpr std::uint32_t kPwmRate_Hz = gain_table::kPwmRate_Hz;
static_assert(PwmRateIsTimed(kPwmRate_Hz) &&
                  PwmHalfPeriodCounts(kPwmRate_Hz) == gain_table::kPwmHalfPeriodCounts,
              "the PWM rate must be timed by TIM1's 168 MHz within 0.5 %, at the ARR codegen "
              "wrote");
static_assert(gain_table::kDutyMax <= kHardwareMaxDuty &&
                  gain_table::kConverterDutyMax <= kHardwareMaxDuty,
              "the design or the machine needs more than the forward converter's 50 % duty");

ControlPath control_path;
volatile std::uint32_t control_periods = 0;

// The set-point input and the schedule (a scheduled build only).
SetPointSchedule set_point_schedule;

std::uint32_t ReadSetPointNow() {
  StartSetPointConversion();
  while (!SetPointConversionDone()) {
  }
  return TakeSetPointConversion();
}

void HandOverGains(const controller::ScheduledGains& gains) {
  MaskControlInterrupt();
  control_path.SetGains(gains);
  UnmaskControlInterrupt();
}

}  // namespace
}  // namespace gmaw::fw

extern "C" void gmaw_control_interrupt() {
  using namespace gmaw::fw;
  const AdcPair sample = TakeConversions();
  const std::uint32_t compare = control_path.Step(sample.i_w_counts, sample.u_arc_counts);
  if (control_path.tripped()) EnterSafeState();
  SetPwmCompare(compare);
  control_periods = control_periods + 1;
}

extern "C" void gmaw_fault_handler() { gmaw::fw::EnterSafeState(); }

extern "C" void gmaw_main() {
  using namespace gmaw::fw;
  const bool watchdog_reset = (Rcc().CSR & rcc::kCsrIwdgReset) != 0;
  Rcc().CSR = Rcc().CSR | rcc::kCsrRemoveFlags;
  if (watchdog_reset || !StartClocks168MHz()) EnterSafeState();

  if constexpr (gain_table::kExcitationBuild) {
    // The identification experiment: the PRBS open loop, the controller off.
    control_path.InitExcitation(gain_table::kExcitation, gain_table::kControllerConfig, kBoard,
                                PwmHalfPeriodCounts(kPwmRate_Hz), gain_table::kDutyMax);
  } else {
    control_path.Init(gain_table::kControllerConfig, kBoard, PwmHalfPeriodCounts(kPwmRate_Hz),
                      gain_table::kDutyMax);
  }
  StartCurrentSensing();
  if constexpr (gain_table::kScheduled && !gain_table::kExcitationBuild) {
    // The gains at the operator's set-point before the first step.
    StartSetPointSensing(gain_table::kSetPointAdcChannel, gain_table::kSetPointGpioPort,
                         gain_table::kSetPointGpioPin);
    set_point_schedule.Init(gain_table::kSchedule, gain_table::kScheduleSize, kSetPointInput,
                            ReadSetPointNow());
    HandOverGains(set_point_schedule.gains());
    StartSetPointConversion();
  }
  StartPwm(PwmHalfPeriodCounts(kPwmRate_Hz), gain_table::kPwmPeriodsPerControlStep);
  StartWatchdog();

  std::uint32_t refreshed_at = control_periods;
  std::uint32_t read_at = refreshed_at;
  for (;;) {
    WaitForInterrupt();
    const std::uint32_t now = control_periods;
    if (now != refreshed_at) {
      RefreshWatchdog();
      refreshed_at = now;
    }
    if constexpr (gain_table::kScheduled && !gain_table::kExcitationBuild) {
      if (now - read_at >= gain_table::kSetPointReadingPeriods && SetPointConversionDone()) {
        read_at = now;
        if (set_point_schedule.Reading(TakeSetPointConversion())) {
          HandOverGains(set_point_schedule.gains());
        }
        StartSetPointConversion();
      }
    }
  }
}
