#pragma once
// The operator's set-point input and the gain schedule it drives, as the
// main loop runs them between control steps (gain_table::kScheduled):
//
//   s_raw = (counts - offset_counts) x per_count        (12-bit ADC1 reading)
//   s_f   = SetPointFilter(s_raw)                       (lag and deadband)
//   when the set-point in use changes:
//     gains = InterpolateGains(kSchedule, s_in_use)     (gain_schedule.h)
//
// and the caller hands `gains` to ControlPath::SetGains with the control
// interrupt masked for the copy only. The interpolation runs here, in the
// main loop, never in the control step.
//
// Plain C++ with no register access, so the test image on the emulated
// Cortex-M4F and the host run exactly this code.

#include <cstdint>

#include "gmaw/controller/gain_schedule.h"

namespace gmaw::fw {

// The input's scaling and filter (machine.json's set_point_input, through
// generated/gain_table.hpp: board_config.hpp's kSetPointInput).
struct SetPointInputConfig {
  float per_count = 0.0f;      // set-point unit per count
  float offset_counts = 0.0f;  // counts at set-point 0
  controller::SetPointFilterConfig filter;
};

constexpr bool SetPointInputConfigIsValid(const SetPointInputConfig& c) {
  return c.per_count > 0.0f && c.offset_counts >= 0.0f &&
         controller::SetPointFilterConfigIsValid(c.filter);
}

class SetPointSchedule {
 public:
  // The grid `points[0 .. size)` (ScheduleIsValid), the input, and its
  // first reading: the filter starts settled there, and gains() are the
  // schedule's at that set-point.
  void Init(const controller::ScheduledGains* points, std::uint32_t size,
            const SetPointInputConfig& input, std::uint32_t first_counts) {
    points_ = points;
    size_ = size;
    input_ = input;
    filter_.Init(input.filter, SetPoint(first_counts));
    gains_ = controller::InterpolateGains(points_, size_, filter_.in_use());
  }

  // One reading of the input. True when the set-point in use moved beyond
  // the deadband: gains() then hold the schedule's gains there.
  bool Reading(std::uint32_t counts) {
    if (!filter_.Step(SetPoint(counts))) return false;
    gains_ = controller::InterpolateGains(points_, size_, filter_.in_use());
    return true;
  }

  float SetPoint(std::uint32_t counts) const {
    return (static_cast<float>(counts) - input_.offset_counts) * input_.per_count;
  }
  const controller::ScheduledGains& gains() const { return gains_; }
  float set_point_in_use() const { return filter_.in_use(); }
  float set_point_filtered() const { return filter_.filtered(); }

 private:
  const controller::ScheduledGains* points_ = nullptr;
  std::uint32_t size_ = 0;
  SetPointInputConfig input_;
  controller::SetPointFilter filter_;
  controller::ScheduledGains gains_;
};

}  // namespace gmaw::fw
