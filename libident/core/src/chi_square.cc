#include "gmaw/core/chi_square.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gmaw {

double ChiSquareSurvival(double x, int dof) {
  if (!(x > 0) || dof < 1) return 1.0;
  const double h = x / 2;
  double sum = 0, term = 0;
  if (dof % 2 == 0) {
    term = 1;
    for (int j = 0; j < dof / 2; ++j) {
      if (j > 0) term *= h / j;
      sum += term;
    }
    return std::min(1.0, std::exp(-h) * sum);
  }
  term = std::sqrt(x) * std::sqrt(2.0 / std::numbers::pi);
  for (int j = 0; 2 * j + 3 <= dof; ++j) {
    if (j > 0) term *= x / (2 * j + 1);
    sum += term;
  }
  return std::min(1.0, std::erfc(std::sqrt(h)) + std::exp(-h) * sum);
}

}  // namespace gmaw
