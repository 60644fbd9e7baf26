#pragma once
// The chi-square distribution's upper tail, for the tests that judge a
// weighted residual against its degrees of freedom (a family's degree,
// the logs' agreement).

namespace gmaw {

// P(chi^2_dof > x), exact for a whole number dof >= 1 (the finite series
// of the regularised upper incomplete gamma function Q(dof/2, x/2): for an
// even dof e^{-x/2} sum_{j<dof/2} (x/2)^j / j!, for an odd one erfc(sqrt(x/2))
// plus e^{-x/2} times the half-integer terms). 1 for x <= 0 or dof < 1.
double ChiSquareSurvival(double x, int dof);

}  // namespace gmaw
