#include "gmaw/ident/identification_options.h"

#include <cmath>
#include <sstream>

namespace gmaw {

bool IdentificationOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  const auto finite_non_negative = [](double x) { return std::isfinite(x) && x >= 0; };
  if (!finite_non_negative(exclude_after_switch_s)) {
    why << "exclude_after_switch_s = " << exclude_after_switch_s << " must be finite and >= 0";
  } else if (!finite_non_negative(exclude_before_switch_s)) {
    why << "exclude_before_switch_s = " << exclude_before_switch_s << " must be finite and >= 0";
  } else if (min_segments < 1) {
    why << "min_segments = " << min_segments << " must be >= 1";
  } else if (global_max_evaluations < 1) {
    why << "global_max_evaluations = " << global_max_evaluations << " must be >= 1";
  } else if (max_iterations < 1) {
    why << "max_iterations = " << max_iterations << " must be >= 1";
  } else if (!(converged_cost_change > 0 && std::isfinite(converged_cost_change))) {
    why << "converged_cost_change = " << converged_cost_change << " must be finite and > 0";
  } else if (!(parameter_tolerance > 0 && std::isfinite(parameter_tolerance))) {
    why << "parameter_tolerance = " << parameter_tolerance << " must be finite and > 0";
  } else if (max_lag < 1) {
    why << "max_lag = " << max_lag << " must be >= 1";
  } else if (!(max_relative_std_error > 0 && std::isfinite(max_relative_std_error))) {
    why << "max_relative_std_error = " << max_relative_std_error << " must be finite and > 0";
  } else if (!(max_abs_correlation > 0 && max_abs_correlation <= 1)) {
    why << "max_abs_correlation = " << max_abs_correlation << " must be in (0, 1]";
  } else if (!(std::isfinite(segmentation.threshold_V) && segmentation.threshold_V > 0)) {
    why << "segmentation.threshold_V = " << segmentation.threshold_V << " must be finite and > 0";
  }
  const std::string message = why.str();
  if (error != nullptr) *error = message;
  return message.empty();
}

}  // namespace gmaw
