// The acquisition: its noise is the Gaussian asked for, its ADC quantises
// and saturates as a 12-bit converter does, E_W is logged as commanded,
// and a seed fixes every number.

#include "gmaw/sim/acquisition.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace gmaw {
namespace {

constexpr int kSamples = 200000;
// Four standard errors: exceeded once in 16 000 runs by chance.
constexpr double kAcquisitionStandardErrors = 4.0;
// The Kolmogorov-Smirnov distance of n draws from their own law stays under
// 1.95 / sqrt(n) with probability 0.999.
constexpr double kKolmogorovSmirnov999 = 1.95;

AcquisitionOptions IdealConverter() {
  AcquisitionOptions options;
  options.adc_bits = 0;
  return options;
}

double StandardNormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(Acquisition, CurrentNoiseIsCentredWithTheConfiguredDeviation) {
  AcquisitionOptions options = IdealConverter();
  options.current_noise_sd_A = 3.0;
  Acquisition acquisition(options, 42);
  std::vector<double> noise;
  for (int k = 0; k < kSamples; ++k) {
    noise.push_back(acquisition.Sample(21.1, 200.0, 20.0).i_w_A - 200.0);
  }
  const double mean = std::accumulate(noise.begin(), noise.end(), 0.0) / kSamples;
  double m2 = 0;
  for (const double n : noise) m2 += (n - mean) * (n - mean);
  const double sd = std::sqrt(m2 / (kSamples - 1));
  EXPECT_NEAR(mean, 0.0, kAcquisitionStandardErrors * 3.0 / std::sqrt(kSamples));
  EXPECT_NEAR(sd, 3.0, kAcquisitionStandardErrors * 3.0 / std::sqrt(2.0 * kSamples));
}

TEST(Acquisition, VoltageNoiseIsGaussianOutToItsTails) {
  // The ziggurat's layers, wedges and tail (beyond 3.44 sd) must all come
  // out right: the empirical law against the normal one from -4.5 to 4.5 sd.
  AcquisitionOptions options = IdealConverter();
  options.voltage_noise_sd_V = 1.0;
  Acquisition acquisition(options, 7);
  std::vector<double> z;
  for (int k = 0; k < kSamples; ++k) {
    z.push_back(acquisition.Sample(21.1, 0.0, 0.0).u_arc_V);
  }
  std::sort(z.begin(), z.end());
  double distance = 0;
  for (double x = -4.5; x <= 4.5; x += 0.05) {
    const auto below = std::lower_bound(z.begin(), z.end(), x) - z.begin();
    distance = std::max(distance, std::abs(static_cast<double>(below) / kSamples -
                                           StandardNormalCdf(x)));
  }
  EXPECT_LT(distance, kKolmogorovSmirnov999 / std::sqrt(kSamples));
  // Some draws come from the tail, and it is as thin as a normal's.
  const auto tail = std::count_if(z.begin(), z.end(), [](double v) { return std::abs(v) > 3.5; });
  const double expected_tail = 2 * (1 - StandardNormalCdf(3.5)) * kSamples;
  EXPECT_GT(tail, 0);
  EXPECT_NEAR(static_cast<double>(tail), expected_tail,
              kAcquisitionStandardErrors * std::sqrt(expected_tail));
}

TEST(Acquisition, TheSourceVoltageIsLoggedAsCommanded) {
  Acquisition acquisition(AcquisitionOptions{}, 1);  // noise and ADC on
  for (const double e_w : {0.0, 21.1, 23.1, 99.999}) {
    EXPECT_EQ(acquisition.Sample(e_w, 150.0, 20.0).e_w_V, e_w);
  }
}

TEST(AdcChannel, TwelveBitsOverPlusMinus1024AmperesGiveHalfAmpereCodes) {
  const AdcChannel adc(12, 1024.0);
  EXPECT_EQ(adc.lsb(), 0.5);
  EXPECT_EQ(adc.min_value(), -1024.0);
  EXPECT_EQ(adc.max_value(), 1023.5);
  for (double x = -300.0; x < 700.0; x += 0.37) {
    const double y = adc.Convert(x);
    EXPECT_LE(std::abs(y - x), 0.25) << x;
    EXPECT_EQ(std::fmod(y, 0.5), 0.0) << x;
  }
}

TEST(AdcChannel, ClampsAndFlagsValuesBeyondFullScale) {
  const AdcChannel adc(12, 128.0);
  bool saturated = false;
  EXPECT_EQ(adc.Convert(500.0, &saturated), adc.max_value());
  EXPECT_TRUE(saturated);
  EXPECT_EQ(adc.Convert(-500.0, &saturated), adc.min_value());
  EXPECT_TRUE(saturated);
  EXPECT_EQ(adc.Convert(20.0, &saturated), 20.0);
  EXPECT_FALSE(saturated);
}

TEST(AdcChannel, NeverLogsANegativeZero) {
  const AdcChannel adc(12, 1024.0);
  EXPECT_FALSE(std::signbit(adc.Convert(-0.1)));
}

TEST(Acquisition, SaturatedSamplesAreFlagged) {
  AcquisitionOptions options;
  options.current_full_scale_A = 256;
  Acquisition acquisition(options, 1);
  const AcquiredSample sample = acquisition.Sample(21.1, 400.0, 20.0);
  EXPECT_TRUE(sample.current_saturated);
  EXPECT_FALSE(sample.voltage_saturated);
  EXPECT_EQ(sample.i_w_A, 255.875);  // the top code, 256 - 512/4096
}

TEST(Acquisition, TheSameSeedGivesTheSameSamplesAndAnotherSeedOthers) {
  Acquisition a(AcquisitionOptions{}, 5), b(AcquisitionOptions{}, 5), c(AcquisitionOptions{}, 6);
  int differences = 0;
  for (int k = 0; k < 1000; ++k) {
    const AcquiredSample x = a.Sample(21.1, 150.0, 20.0);
    const AcquiredSample y = b.Sample(21.1, 150.0, 20.0);
    const AcquiredSample z = c.Sample(21.1, 150.0, 20.0);
    ASSERT_EQ(x.i_w_A, y.i_w_A);
    ASSERT_EQ(x.u_arc_V, y.u_arc_V);
    differences += x.i_w_A != z.i_w_A;
  }
  EXPECT_GT(differences, 500);
}

TEST(AcquisitionOptions, RefuseWhatNoConverterDoes) {
  AcquisitionOptions options;
  options.rate_Hz = 0;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
  options = {};
  options.current_noise_sd_A = -1;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
  options = {};
  options.adc_bits = 40;
  EXPECT_THROW(Acquisition(options, 1), std::invalid_argument);
  EXPECT_THROW(AdcChannel(12, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
