#include "gmaw/log/log_set_point.h"

#include <string>

#include "gmaw/core/errors.h"

namespace gmaw {

std::optional<SetPoint> LogSetPoint(const WeldLog& log) {
  std::optional<SetPoint> found;
  std::string found_text;
  for (const auto& [key, value] : log.metadata) {
    if (key != "set_point") continue;
    const SetPoint set_point =
        ParseSetPoint(value, log.path + ": metadata `# set_point: " + value + "`");
    if (found && (found->variable != set_point.variable || found->value != set_point.value)) {
      throw InputError(log.path + ": two set-points in the metadata, `# set_point: " +
                       found_text + "` and `# set_point: " + value + "`");
    }
    found = set_point;
    found_text = value;
  }
  return found;
}

}  // namespace gmaw
