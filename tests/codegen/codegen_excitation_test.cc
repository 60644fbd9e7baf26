// The excitation build's register and levels (gain_table.h
// MakePrbsExcitationConfig): what gmaw-sim's PRBS runs, the firmware's
// freestanding register reproduces, and levels the design's E_W limits
// do not hold are refused.

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/codegen/gain_table.h"
#include "gmaw/controller/prbs_excitation.h"
#include "gmaw/core/errors.h"
#include "gmaw/sim/excitation.h"

namespace gmaw {
namespace {

ExcitationOptions Prbs(double e0, double amplitude, double band_high_Hz) {
  ExcitationOptions o;
  o.kind = ExcitationKind::kPrbs;
  o.e_w_V = e0;
  o.amplitude_V = amplitude;
  o.band_high_Hz = band_high_Hz;
  return o;
}

TEST(PrbsExcitationConfig, TheFirmwaresRegisterGivesTheSimulatorsSequence) {
  for (const double rate_Hz : {20000.0, 45000.0, 100000.0}) {
    for (const std::uint64_t seed : {1u, 7u, 12345u}) {
      const ExcitationOptions options = Prbs(21.1, 3.0, 0.1 * rate_Hz);
      const controller::PrbsExcitationConfig c =
          MakePrbsExcitationConfig(options, rate_Hz, seed, 0.05, 0.0, 100.0);
      ASSERT_TRUE(controller::PrbsExcitationConfigIsValid(c));
      Excitation simulated(options, rate_Hz, seed);
      controller::PrbsExcitation firmware;
      firmware.Init(c);
      for (std::uint32_t k = 0; k < c.length_samples; ++k) {
        ASSERT_EQ(firmware.Next_V(), static_cast<float>(simulated.Next_V()))
            << rate_Hz << " Hz, seed " << seed << ", sample " << k;
      }
      // After its length the power stage is off.
      EXPECT_EQ(firmware.Next_V(), 0.0f);
      EXPECT_TRUE(firmware.finished());
      EXPECT_EQ(c.length_samples, static_cast<std::uint32_t>(std::lround(0.05 * rate_Hz)));
    }
  }
}

TEST(PrbsExcitationConfig, RefusesLevelsOutsideTheDesignsLimitsAndAnEmptyExperiment) {
  try {
    MakePrbsExcitationConfig(Prbs(99, 3, 5000), 100000, 1, 1.0, 0.0, 100.0);
    ADD_FAILURE() << "E_W up to 102 V was taken for limits [0, 100] V";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("leaves the design's E_W limits"));
  }
  EXPECT_THROW(MakePrbsExcitationConfig(Prbs(21.1, 3, 5000), 100000, 1, 1e-9, 0.0, 100.0),
               InputError);
  // The simulator's own refusal (an amplitude above E_0) is an input error too.
  EXPECT_THROW(MakePrbsExcitationConfig(Prbs(2, 3, 5000), 100000, 1, 1.0, 0.0, 100.0),
               InputError);
}

}  // namespace
}  // namespace gmaw
