// The chi-square distribution's upper tail against its tabulated 5 % and
// 1 % points.

#include "gmaw/core/chi_square.h"

#include <gtest/gtest.h>

namespace gmaw {
namespace {

// The tables give the quantiles to 4 significant digits: the tail there is
// the nominal level to about 1e-4 of it.
constexpr double kTabulatedQuantileTolerance = 2e-5;

TEST(ChiSquareSurvival, IsTheTabulatedLevelAtTheTabulatedQuantiles) {
  struct Row {
    int dof;
    double x5, x1;  // the 5 % and 1 % points
  };
  for (const Row& row : {Row{1, 3.8415, 6.6349}, Row{2, 5.9915, 9.2103}, Row{3, 7.8147, 11.3449},
                         Row{4, 9.4877, 13.2767}, Row{7, 14.0671, 18.4753},
                         Row{10, 18.3070, 23.2093}}) {
    EXPECT_NEAR(ChiSquareSurvival(row.x5, row.dof), 0.05, kTabulatedQuantileTolerance) << row.dof;
    EXPECT_NEAR(ChiSquareSurvival(row.x1, row.dof), 0.01, kTabulatedQuantileTolerance) << row.dof;
  }
}

TEST(ChiSquareSurvival, IsOneAtZeroAndFallsToZero) {
  EXPECT_EQ(ChiSquareSurvival(0, 3), 1.0);
  EXPECT_EQ(ChiSquareSurvival(-1, 3), 1.0);
  EXPECT_EQ(ChiSquareSurvival(5, 0), 1.0);  // no degrees of freedom: nothing to test
  EXPECT_LT(ChiSquareSurvival(200, 2), 1e-40);
  EXPECT_GT(ChiSquareSurvival(1.0, 2), ChiSquareSurvival(1.1, 2));
  // dof 2: exactly e^{-x/2}.
  EXPECT_DOUBLE_EQ(ChiSquareSurvival(3.0, 2), 0.22313016014842982);
}

}  // namespace
}  // namespace gmaw
