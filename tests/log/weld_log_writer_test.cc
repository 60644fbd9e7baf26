// The weld-log writer: gmaw's own format, which reads back bit for bit and
// gives the same bytes for the same log, written whole or not at all.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "gmaw/core/file_io.h"
#include "gmaw/core/random.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

WeldLog SmallLog() {
  WeldLog log;
  log.metadata = {{"source", "gmaw-sim"}, {"seed", "7"}};
  log.time_s = {0.0, 2e-5, 4e-5};
  log.e_w_V = {21.1, 21.1, 40.0};
  log.i_w_A = {137.5, 140.25, 150.0};
  log.u_arc_V = {23.1, 2.0, 1.5};
  return log;
}

TEST(WeldLogWriter, WritesMetadataHeaderAndShortestNumbers) {
  EXPECT_EQ(FormatWeldLog(SmallLog()),
            "# source: gmaw-sim\n# seed: 7\n"
            "t_s,e_w_V,i_w_A,u_arc_V\n"
            "0,21.1,137.5,23.1\n"
            "2e-05,21.1,140.25,2\n"
            "4e-05,40,150,1.5\n");
}

TEST(WeldLogWriter, LeavesOutTheColumnsALogDoesNotHave) {
  WeldLog log = SmallLog();
  log.metadata.clear();
  log.e_w_V.clear();
  EXPECT_EQ(FormatWeldLog(log),
            "t_s,i_w_A,u_arc_V\n0,137.5,23.1\n2e-05,140.25,2\n4e-05,150,1.5\n");
}

// The signals read back to the same float32, bit for bit; a time to within
// TimeColumn::kTimeResolution of its step (what the column keeps of it),
// and the text is then the same.
TEST(WeldLogWriter, ReadsBackBitForBitWithItsMetadata) {
  Random random(20240611);
  WeldLog log;
  log.metadata = {{"rate_Hz", "50000"}};
  double t = 0;
  for (int k = 0; k < 2000; ++k) {
    t += random.Uniform(1e-5, 3e-5);
    log.time_s.push_back(t);
    log.e_w_V.push_back(random.Uniform(0, 100));
    log.i_w_A.push_back(random.Normal(180, 60));
    log.u_arc_V.push_back(random.LogNormal(15, 10));
  }
  const WeldLog read = ParseWeldLog(FormatWeldLog(log), "round-trip.csv");
  EXPECT_EQ(read.metadata, log.metadata);
  ASSERT_EQ(read.time_s.size(), log.time_s.size());
  for (std::size_t k = 0; k < log.size(); ++k) {
    const double step_s = k + 1 < log.size() ? log.time_s[k + 1] - log.time_s[k]
                                             : log.time_s[k] - log.time_s[k - 1];
    ASSERT_NEAR(read.time_s[k], log.time_s[k], TimeColumn::kTimeResolution * step_s) << k;
  }
  EXPECT_EQ(read.e_w_V, log.e_w_V);
  EXPECT_EQ(read.i_w_A, log.i_w_A);
  EXPECT_EQ(read.u_arc_V, log.u_arc_V);
}

TEST(WeldLogWriter, RefusesALogItCouldNotReadBack) {
  WeldLog ragged = SmallLog();
  ragged.i_w_A.pop_back();
  EXPECT_THROW(FormatWeldLog(ragged), std::invalid_argument);
  WeldLog not_finite = SmallLog();
  not_finite.u_arc_V.Set(1, std::numeric_limits<double>::quiet_NaN());
  EXPECT_THROW(FormatWeldLog(not_finite), std::invalid_argument);
  WeldLog backwards = SmallLog();
  backwards.time_s.Set(2, backwards.time_s[1]);
  EXPECT_THROW(
      {
        try {
          FormatWeldLog(backwards);
        } catch (const std::invalid_argument& error) {
          EXPECT_THAT(error.what(), HasSubstr("time does not increase at sample 2"));
          throw;
        }
      },
      std::invalid_argument);
  WeldLog bad_key = SmallLog();
  bad_key.metadata = {{"a:b", "c"}};
  EXPECT_THROW(FormatWeldLog(bad_key), std::invalid_argument);
  WeldLog two_lines = SmallLog();
  two_lines.metadata = {{"note", "one\ntwo"}};
  EXPECT_THROW(FormatWeldLog(two_lines), std::invalid_argument);
  EXPECT_THROW(FormatWeldLog(WeldLog{}), std::invalid_argument);
}

TEST(WeldLogWriter, LeavesThePreviousFileWhenTheLogIsRefused) {
  const auto directory = std::filesystem::path(GMAW_BINARY_DIR) / "weld_log_writer_test";
  std::filesystem::create_directories(directory);
  const std::string path = (directory / "weld.csv").string();
  WriteWeldLog(path, SmallLog());
  WeldLog ragged = SmallLog();
  ragged.u_arc_V.pop_back();
  EXPECT_THROW(WriteWeldLog(path, ragged), std::invalid_argument);
  EXPECT_EQ(ReadFile(path), FormatWeldLog(SmallLog()));
}

}  // namespace
}  // namespace gmaw
