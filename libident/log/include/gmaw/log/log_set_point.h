#pragma once
// The set-point a weld log was recorded at (gmaw/model/set_point.h), from
// its `# set_point: 6.5 m/min` metadata line.

#include <optional>

#include "gmaw/log/weld_log.h"
#include "gmaw/model/set_point.h"

namespace gmaw {

// The log's `set_point` metadata, or nullopt when it has none. Throws
// InputError naming the log and the line's text when it is malformed
// (ParseSetPoint).
std::optional<SetPoint> LogSetPoint(const WeldLog& log);

}  // namespace gmaw
