#include "gmaw/log/sample_column.h"

#include <cmath>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "gmaw/core/random.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {
namespace {

constexpr std::size_t kBlock = TimeColumn::kBlockSamples;

// Every time read back within the column's promise of its given value.
void ExpectKeptWithinResolution(const TimeColumn& column, const std::vector<double>& given,
                                double step_s) {
  ASSERT_EQ(column.size(), given.size());
  for (std::size_t k = 0; k < given.size(); ++k) {
    ASSERT_NEAR(column[k], given[k], TimeColumn::kTimeResolution * step_s) << "sample " << k;
  }
}

TEST(TimeColumn, KeepsAUniformClockWithoutBytesPerSample) {
  // Three hours at 100 kHz would be 8.6 GB as doubles; 10 blocks stand in.
  constexpr double kStep_s = 1e-5;
  constexpr double kStart_s = 10'800.0;  // late in a log, where doubles are coarsest
  std::vector<double> given;
  TimeColumn column;
  for (std::size_t k = 0; k < 10 * kBlock + 17; ++k) {
    given.push_back(kStart_s + static_cast<double>(k) * kStep_s);
    column.push_back(given.back());
  }
  ExpectKeptWithinResolution(column, given, kStep_s);
  EXPECT_EQ(column.census().uniform, 10u);
  EXPECT_EQ(column.census().offsets + column.census().as_written, 0u);
  // The blocks' lines (32 bytes each, at most doubled by the vector's
  // growth) and the last block still being filled, as doubles: no more.
  EXPECT_LE(column.bytes(), 2 * 32 * 10 + 8 * kBlock);
}

TEST(TimeColumn, KeepsAJitteredClockInFourBytesASample) {
  constexpr double kStep_s = 2e-5;
  Random random(314);
  std::vector<double> given;
  TimeColumn column;
  double t = 0;
  for (std::size_t k = 0; k < 8 * kBlock; ++k) {
    t += kStep_s * (1 + 0.01 * random.Uniform(-1, 1));  // 1 % jitter, as a free-running DAQ
    given.push_back(t);
    column.push_back(t);
  }
  ExpectKeptWithinResolution(column, given, kStep_s);
  EXPECT_EQ(column.census().offsets, 8u);
  EXPECT_EQ(column.census().as_written, 0u);
}

TEST(TimeColumn, KeepsABlockWithAGapAsWritten) {
  constexpr double kStep_s = 1e-5;
  std::vector<double> given;
  TimeColumn column;
  double t = 0;
  for (std::size_t k = 0; k < 4 * kBlock; ++k) {
    t += k == kBlock + 300 ? 2.9e-3 : kStep_s;  // a 2.9 ms hole in the second block
    given.push_back(t);
    column.push_back(t);
  }
  ExpectKeptWithinResolution(column, given, kStep_s);
  EXPECT_EQ(column.census().as_written, 1u);
  EXPECT_EQ(column.census().uniform, 3u);
  // The gap itself is exact: the reader measures it.
  EXPECT_DOUBLE_EQ(column[kBlock + 300] - column[kBlock + 299],
                   given[kBlock + 300] - given[kBlock + 299]);
}

TEST(TimeColumn, UniformIsTheClockItNames) {
  const TimeColumn column = TimeColumn::Uniform(0.5, 1e-6, 3 * kBlock + 5);
  ASSERT_EQ(column.size(), 3 * kBlock + 5);
  for (const std::size_t k : {std::size_t{0}, kBlock - 1, kBlock, 3 * kBlock + 4}) {
    EXPECT_NEAR(column[k], 0.5 + static_cast<double>(k) * 1e-6, 1e-6 * TimeColumn::kTimeResolution);
  }
  EXPECT_EQ(column.census().uniform, 3u);
}

TEST(TimeColumn, ForEachVisitsEveryTimeInOrderAsIndexingReadsIt) {
  // A uniform block, a jittered one, one with a gap and an unfinished one.
  Random random(2718);
  TimeColumn column;
  double t = 0;
  for (std::size_t k = 0; k < 3 * kBlock + 100; ++k) {
    const double jitter = k >= kBlock && k < 2 * kBlock ? 1e-7 * random.Uniform(-1, 1) : 0.0;
    t += (k == 2 * kBlock + 10 ? 1e-3 : 1e-5) + jitter;
    column.push_back(t);
  }
  ASSERT_EQ(column.census().uniform, 1u);
  ASSERT_EQ(column.census().offsets, 1u);
  ASSERT_EQ(column.census().as_written, 1u);
  std::size_t visited = 0;
  column.ForEach([&](std::size_t k, double t_s) {
    EXPECT_EQ(k, visited++);
    EXPECT_EQ(t_s, column[k]) << k;
  });
  EXPECT_EQ(visited, column.size());
  std::size_t steps = 0;
  column.ForEachStep([&](std::size_t k, double step_s) {
    ++steps;
    EXPECT_EQ(step_s, column[k + 1] - column[k]) << k;
  });
  EXPECT_EQ(steps, column.size() - 1);
}

TEST(SampleColumn, RoundsToFloat32AndNoFurther) {
  SampleColumn column = {21.1, 137.5, -0.0625};
  EXPECT_EQ(column[0], static_cast<double>(21.1f));
  EXPECT_EQ(column[1], 137.5);  // an ADC's code times its step is exact
  EXPECT_EQ(column[2], -0.0625);
  column.Set(1, 1.0 / 3.0);
  EXPECT_NEAR(column[1], 1.0 / 3.0, 0x1p-24 / 3.0);
}

TEST(WeldLogStorage, AUniformLogTakesTwelveBytesASample) {
  WeldLog log;
  constexpr std::size_t kSamples = 64 * kBlock;
  for (std::size_t k = 0; k < kSamples; ++k) {
    log.time_s.push_back(static_cast<double>(k) / 100e3);
    log.e_w_V.push_back(21.1);
    log.i_w_A.push_back(200.0 + 0.5 * static_cast<double>(k % 400));
    log.u_arc_V.push_back(20.0);
  }
  const WeldLog read = ParseWeldLog(FormatWeldLog(log), "uniform.csv");
  const std::size_t signals = read.e_w_V.capacity() + read.i_w_A.capacity() + read.u_arc_V.capacity();
  const double bytes_per_sample =
      static_cast<double>(signals * sizeof(float) + read.time_s.bytes()) / kSamples;
  // 12 for the three signals; the time's block lines and the reader's room
  // for the rows it foresaw (5 % over) add under one more.
  EXPECT_LT(bytes_per_sample, 13.0);
  EXPECT_EQ(read.time_s.census().offsets + read.time_s.census().as_written, 0u);
}

TEST(WeldLogStorage, AToolThatMeasuresTheWeldKeepsNoSourceVoltage) {
  LogReadOptions measuring;
  measuring.keep_source_voltage = false;
  const std::string text = "t_s,e_w_V,i_w_A,u_arc_V\n0,21.1,100,20\n1e-5,21.1,101,20\n";
  const WeldLog weld = ParseWeldLog(text, "weld.csv", measuring);
  EXPECT_TRUE(weld.e_w_V.empty());
  EXPECT_EQ(weld.i_w_A[1], 101.0);
  EXPECT_EQ(ParseWeldLog(text, "weld.csv").e_w_V.size(), 2u);
}

}  // namespace
}  // namespace gmaw
