// The weld-log reader against the CSV of INTERFACES.md: the dialects that
// acquisition systems export, and every kind of bad input, which must be
// refused with the file, line and column named.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/random.h"
#include "gmaw/log/weld_log.h"
#include "testing/input_error.h"

namespace gmaw {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Pair;
using ::testing::StartsWith;

// Unit conversions multiply by a power of ten that is not exact in binary
// (1e-3, 1e-6): one rounding, so a few ulps of the value.
constexpr double kUnitConversionTolerance = 1e-12;

std::string ReaderErrorOf(std::string_view text, const LogReadOptions& options = {}) {
  return testing::InputErrorOf([&] { ParseWeldLog(text, "weld.csv", options); });
}

TEST(WeldLogReader, ReadsMetadataColumnsAndSamplesOfGmawsOwnFormat) {
  const WeldLog log = ParseWeldLog(
      "# source: bench 3\n# wire: ER70S-6 1.2 mm\n# a plain comment\n"
      "t_s,e_w_V,i_w_A,u_arc_V\n"
      "0,21.1,137.5,23.1\n"
      "2e-05,21.2,138,3.5\n",
      "weld.csv");
  EXPECT_THAT(log.metadata, ElementsAre(Pair("source", "bench 3"),
                                        Pair("wire", "ER70S-6 1.2 mm")));
  EXPECT_EQ(log.Metadata("wire"), "ER70S-6 1.2 mm");
  EXPECT_EQ(log.Metadata("operator"), "");
  EXPECT_THAT(log.time_s, ElementsAre(0.0, 2e-5));
  EXPECT_THAT(log.e_w_V, ElementsAre(21.1, 21.2));
  EXPECT_THAT(log.i_w_A, ElementsAre(137.5, 138.0));
  EXPECT_THAT(log.u_arc_V, ElementsAre(23.1, 3.5));
  EXPECT_EQ(log.path, "weld.csv");
}

TEST(WeldLogReader, DetectsSemicolonsWithDecimalCommas) {
  const WeldLog log = ParseWeldLog("t_s;i_w_A;u_arc_V\n0;137,5;23,25\n0,5;1,0;-2,5\n",
                                   "weld.csv");
  EXPECT_THAT(log.time_s, ElementsAre(0.0, 0.5));
  EXPECT_THAT(log.i_w_A, ElementsAre(137.5, 1.0));
  EXPECT_THAT(log.u_arc_V, ElementsAre(23.25, -2.5));
}

TEST(WeldLogReader, DetectsTabsWithDecimalCommasAfterRowsOfIntegers) {
  const WeldLog log =
      ParseWeldLog("t_s\ti_w_A\tu_arc_V\r\n0\t100\t20\r\n1\t2,25\t3,5\r\n", "weld.csv");
  EXPECT_THAT(log.i_w_A, ElementsAre(100.0, 2.25));
  EXPECT_THAT(log.u_arc_V, ElementsAre(20.0, 3.5));
}

TEST(WeldLogReader, ReadsSemicolonsWithDecimalPoints) {
  const WeldLog log = ParseWeldLog("t_s;i_w_A;u_arc_V\n0;1.5;2\n1;2.5;3\n", "weld.csv");
  EXPECT_THAT(log.i_w_A, ElementsAre(1.5, 2.5));
}

TEST(WeldLogReader, ConvertsUnitSuffixesToSi) {
  const WeldLog log =
      ParseWeldLog("T_MS,I_W_KA,U_ARC_V\n0.5,0.25,20\n1.5,0.3,21\n", "weld.csv");
  EXPECT_NEAR(log.time_s[0], 0.5e-3, kUnitConversionTolerance);
  EXPECT_NEAR(log.time_s[1], 1.5e-3, kUnitConversionTolerance);
  EXPECT_DOUBLE_EQ(log.i_w_A[0], 250.0);
  EXPECT_DOUBLE_EQ(log.i_w_A[1], 300.0);
  const WeldLog micro = ParseWeldLog("t_us,i_w_A,u_arc_V\n10,1,2\n30,1,2\n", "weld.csv");
  EXPECT_NEAR(micro.time_s[1], 30e-6, kUnitConversionTolerance);
}

TEST(WeldLogReader, IgnoresColumnsItDoesNotKnowWhateverTheyHold) {
  const WeldLog log = ParseWeldLog(
      "index,t_s,wire_feed,i_w_A,note,u_arc_V\n1,0,5.4,100,ok,20\n2,1,n/a,101,,21\n",
      "weld.csv");
  EXPECT_THAT(log.i_w_A, ElementsAre(100.0, 101.0));
  EXPECT_FALSE(log.has_source_voltage());
}

TEST(WeldLogReader, MapsAnAcquisitionExportByColumnsAndUnits) {
  LogReadOptions options;
  options.ParseColumnsFlag("time=Time [ms],uarc=Voltage [V],iw=Current");
  options.ParseUnitsFlag("iw=kA");
  const WeldLog log = ParseWeldLog(
      "\"Time [ms]\";\"Voltage [V]\";\"Current\"\n0;20,5;0,1\n0,02;3,5;0,2\n", "scope.csv",
      options);
  EXPECT_NEAR(log.time_s[1], 2e-5, kUnitConversionTolerance);
  EXPECT_THAT(log.u_arc_V, ElementsAre(20.5, 3.5));
  EXPECT_DOUBLE_EQ(log.i_w_A[1], 200.0);
}

TEST(WeldLogReader, LetsUnitsGiveTheUnitANameLacksButNotContradictOne) {
  LogReadOptions options;
  options.ParseUnitsFlag("time=us");
  const WeldLog log = ParseWeldLog("time,i_w_A,u_arc_V\n0,1,2\n20,1,2\n", "weld.csv", options);
  EXPECT_NEAR(log.time_s[1], 20e-6, kUnitConversionTolerance);
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n20,1,2\n", options),
              HasSubstr("'t_s' is in s by its name, but --units time=us says otherwise"));
}

TEST(WeldLogReader, RefusesBadColumnAndUnitFlagsNamingTheItem) {
  LogReadOptions options;
  EXPECT_THROW(
      {
        try {
          options.ParseColumnsFlag("time=t,volts=U");
        } catch (const InputError& error) {
          EXPECT_THAT(error.what(), HasSubstr("unknown signal 'volts'"));
          throw;
        }
      },
      InputError);
  EXPECT_THROW(options.ParseColumnsFlag("time"), InputError);
  EXPECT_THROW(
      {
        try {
          options.ParseUnitsFlag("iw=ms");
        } catch (const InputError& error) {
          EXPECT_THAT(error.what(), HasSubstr("'ms' in 'iw=ms' is not a unit of weld current"));
          throw;
        }
      },
      InputError);
}

TEST(WeldLogReader, NamesTheMissingColumnAndWhatTheHeaderHas) {
  EXPECT_THAT(ReaderErrorOf("# rig: 2\ntime,i_w_A,u_arc_V\n0,1,2\n"),
              AllOf(StartsWith("weld.csv:2: no time column"), HasSubstr("t_ms"),
                    HasSubstr("'time', 'i_w_A', 'u_arc_V'")));
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A\n0,1\n1,2\n"), StartsWith("weld.csv:1: no arc voltage column"));
  LogReadOptions ident;
  ident.require_source_voltage = true;
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n1,2,3\n", ident),
              StartsWith("weld.csv:1: no source voltage column"));
  LogReadOptions renamed;
  renamed.ParseColumnsFlag("time=Zeit");
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n1,2,3\n", renamed),
              HasSubstr("no column named 'Zeit'"));
}

TEST(WeldLogReader, RefusesTwoColumnsForOneSignal) {
  EXPECT_THAT(ReaderErrorOf("t_s,t_ms,i_w_A,u_arc_V\n0,0,1,2\n1,1,2,3\n"),
              HasSubstr("more than one time column: 't_s' (column 1) and 't_ms' (column 2)"));
}

TEST(WeldLogReader, NamesLineAndColumnOfAMalformedNumber) {
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n1,2x5,3\n"),
              StartsWith("weld.csv:3:4: column 'i_w_A': unexpected 'x' in '2x5'"));
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n1,abc,3\n"),
              StartsWith("weld.csv:3:3: column 'i_w_A': expected a number, found 'abc'"));
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n1,,3\n"),
              StartsWith("weld.csv:3:3: column 'i_w_A': empty field"));
}

TEST(WeldLogReader, RefusesACellThatIsNotOneWholeNumberNamingLineAndColumn) {
  // Each in the current's column, which begins at column 3 of line 3; the
  // column named is where the cell stops being a number.
  for (const char* cell : {"+-5", "-+5", "--5", "++5", "5-", "1e", "1e+", ".", "-", "+", "5x",
                           "1.2.3", "1e5e3", "- 5", "0x10", "5 6"}) {
    EXPECT_THAT(ReaderErrorOf(std::string("t_s,i_w_A,u_arc_V\n0,1,2\n1,") + cell + ",3\n"),
                AllOf(StartsWith("weld.csv:3:"), HasSubstr("column 'i_w_A': ")))
        << cell;
  }
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n1,+-5,3\n"),
              StartsWith("weld.csv:3:3: column 'i_w_A': expected a number, found '+-5'"));
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n1,5-,3\n"),
              StartsWith("weld.csv:3:4: column 'i_w_A': unexpected '-' in '5-'"));
}

TEST(WeldLogReader, ReadsASignOnceDigitsADecimalSeparatorAndAnExponent) {
  const WeldLog log = ParseWeldLog(
      "t_s,i_w_A,u_arc_V\n0,+5,-5\n1,.5,5.\n2,-1.5E-3,+2e+2\n3,12345678901234567890,-.25\n",
      "weld.csv");
  EXPECT_THAT(log.i_w_A, ElementsAre(5.0, 0.5, -1.5e-3, 12345678901234567890.0));
  EXPECT_THAT(log.u_arc_V, ElementsAre(-5.0, 5.0, 200.0, -0.25));
  const WeldLog comma = ParseWeldLog("t_s;i_w_A;u_arc_V\n0;+1,5;-2,5\n1;-,5;3\n", "weld.csv");
  EXPECT_THAT(comma.i_w_A, ElementsAre(1.5, -0.5));
  EXPECT_THAT(ReaderErrorOf("t_s;i_w_A;u_arc_V\n0;+-1,5;2\n1;2;3\n"), StartsWith("weld.csv:2:3:"));
}

TEST(WeldLogReader, ReadsCrLfAndCrlfLineEndsAlike) {
  const std::string lf = "# rig: bench 2\nt_s,i_w_A,u_arc_V\n0,1,2\n# moved\n1,3,4\n2,5,6\n";
  const auto with_line_end = [&](const std::string& line_end) {
    std::string text;
    for (char c : lf) text += c == '\n' ? line_end : std::string(1, c);
    return text;
  };
  const WeldLog expected = ParseWeldLog(lf, "weld.csv");
  for (const std::string line_end : {"\r", "\r\n"}) {
    const std::string text = with_line_end(line_end);
    const WeldLog whole = ParseWeldLog(text, "weld.csv");
    EXPECT_EQ(whole.metadata, expected.metadata);
    EXPECT_EQ(whole.time_s, expected.time_s);
    EXPECT_EQ(whole.i_w_A, expected.i_w_A);
    EXPECT_EQ(whole.u_arc_V, expected.u_arc_V);
    // Fed a byte at a time, a CR that ends a piece may be half a CRLF.
    WeldLogStreamReader reader("weld.csv");
    std::string pending;
    for (std::size_t k = 0; k < text.size(); ++k) {
      pending += text[k];
      pending.erase(0, reader.Feed(pending, k + 1 == text.size()));
    }
    EXPECT_EQ(reader.Finish().u_arc_V, expected.u_arc_V);
    // Lines are counted at CRs too: the bad row is named at its line.
    EXPECT_THAT(ReaderErrorOf(text + "3,x,1" + line_end),
                StartsWith("weld.csv:7:3:"));
  }
  // Mixed ends, as a log edited on two systems has them.
  EXPECT_EQ(ParseWeldLog("t_s,i_w_A,u_arc_V\r0,1,2\r\n1,3,4\n", "weld.csv").u_arc_V,
            (std::vector<double>{2, 4}));
}

TEST(WeldLogReader, RefusesNanAndInfinity) {
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,nan\n1,2,3\n"),
              StartsWith("weld.csv:2:5: column 'u_arc_V': 'nan' is not a finite number"));
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,-inf,1\n1,2,3\n"), StartsWith("weld.csv:2:3:"));
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1e999,1\n1,2,3\n"), StartsWith("weld.csv:2:3:"));
}

TEST(WeldLogReader, RefusesTimeThatDoesNotIncrease) {
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n1,1,2\n1,1,2\n"),
              StartsWith("weld.csv:4:1: time does not increase: 1 follows 1 at line 3"));
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n-1,1,2\n"), StartsWith("weld.csv:3:1:"));
}

TEST(WeldLogReader, RefusesEmptyAndSampleLessLogs) {
  EXPECT_THAT(ReaderErrorOf(""), StartsWith("weld.csv:1: empty weld log"));
  EXPECT_THAT(ReaderErrorOf("# only: metadata\n\n"), HasSubstr("empty weld log"));
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n"), HasSubstr("only 0 sample(s)"));
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n"), HasSubstr("only 1 sample(s)"));
}

TEST(WeldLogReader, RefusesATruncatedLastLine) {
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n1,1"),
              StartsWith("weld.csv:3:4: truncated last line: row has 2 field(s)"));
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n1,1,2"),
              StartsWith("weld.csv:3:6: truncated last line: the file does not end"));
}

TEST(WeldLogReader, RefusesRowsWithTooFewOrTooManyFields) {
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1\n1,1,2\n"),
              StartsWith("weld.csv:2:4: row has 2 field(s), the header has 3"));
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2,3\n1,1,2\n"),
              StartsWith("weld.csv:2:6: more fields than the header's 3 columns"));
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n\n1,1,2\n"),
              StartsWith("weld.csv:3: empty row between samples"));
}

TEST(WeldLogReader, AcceptsCommentsBetweenRowsAndBlankLinesAtTheEnd) {
  const WeldLog log = ParseWeldLog(
      "t_s,i_w_A,u_arc_V\n0,1,2\n# torch moved\n1, 2 ,+3\n\n  \r\n# end of weld\n", "weld.csv");
  EXPECT_THAT(log.u_arc_V, ElementsAre(2.0, 3.0));
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n \t\n1,1,2\n"),
              StartsWith("weld.csv:3: empty row between samples"));
  EXPECT_THAT(ReaderErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n# note\n1,x,2\n"), StartsWith("weld.csv:4:3:"));
}

TEST(WeldLogReader, ReportsSampleRateJitterAndGaps) {
  // Steps of 20 us except one of 50 us (a gap) and one of 21 us.
  const WeldLog log = ParseWeldLog(
      "t_us,i_w_A,u_arc_V\n0,1,1\n20,1,1\n40,1,1\n61,1,1\n81,1,1\n131,1,1\n151,1,1\n",
      "weld.csv");
  // Microseconds times 1e-6 round once: an error near 1e-20 s per value.
  constexpr double kPrintedMicrosecondsTolerance = 1e-15;
  constexpr double kRateTolerance_Hz = 1e-6;  // 50 kHz x the relative error above
  EXPECT_NEAR(log.sample_time_s, 20e-6, kPrintedMicrosecondsTolerance);
  EXPECT_NEAR(log.rate_Hz, 50e3, kRateTolerance_Hz);
  ASSERT_EQ(log.gaps.size(), 1u);
  EXPECT_EQ(log.gaps[0].index, 5u);
  EXPECT_NEAR(log.gaps[0].duration_s, 50e-6, kPrintedMicrosecondsTolerance);
  // The five regular steps are 20, 20, 21, 20, 20 us: deviations from the
  // median 0, 0, 1, 0, 0 us, whose standard deviation is sqrt(0.16) us.
  EXPECT_NEAR(log.sample_time_jitter_s, 0.4e-6, kPrintedMicrosecondsTolerance);
}

TEST(WeldLogReader, FlagsFlatTopsAtTheAdcFullScaleButNotASingleMaximum) {
  const WeldLog log = ParseWeldLog(
      "t_s,i_w_A,u_arc_V\n0,100,20\n1,500,30\n2,500,40\n3,500,30\n4,200,40\n5,100,35\n",
      "weld.csv");
  EXPECT_THAT(log.current_saturated, ElementsAre(1u, 2u, 3u));
  EXPECT_TRUE(log.voltage_saturated.empty());  // 40 V twice, never held
  const WeldLog negative =
      ParseWeldLog("t_s,i_w_A,u_arc_V\n0,-5,1\n1,-5,2\n2,10,3\n", "weld.csv");
  EXPECT_THAT(negative.current_saturated, ElementsAre(0u, 1u));
}

class WeldLogFile : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = std::filesystem::path(GMAW_BINARY_DIR) / "weld_log_reader_test";
    std::filesystem::create_directories(directory_);
  }
  std::string PathOf(const std::string& name) const { return (directory_ / name).string(); }
  std::filesystem::path directory_;
};

TEST_F(WeldLogFile, ReadsAFileAndNamesItInMessages) {
  const std::string path = PathOf("good.csv");
  WriteFileAtomically(path, "t_s,i_w_A,u_arc_V\n0,1,2\n1,3,4\n");
  const WeldLog log = ReadWeldLog(path);
  EXPECT_EQ(log.path, path);
  EXPECT_THAT(log.i_w_A, ElementsAre(1.0, 3.0));
  const std::string bad = PathOf("bad.csv");
  WriteFileAtomically(bad, "t_s,i_w_A,u_arc_V\n0,1,2\n1,3,?\n");
  EXPECT_THROW(
      {
        try {
          ReadWeldLog(bad);
        } catch (const InputError& error) {
          EXPECT_THAT(error.what(), StartsWith(bad + ":3:5:"));
          throw;
        }
      },
      InputError);
}

// A log of `rows` samples, longer than the reader's 256-KB buffer, whose
// steps are jittered (a continuum of values) or not (a regular clock:
// few distinct steps, each many times).
WeldLog LongLog(std::size_t rows, bool jittered) {
  Random random(7);
  WeldLog log;
  log.metadata = {{"rig", "bench 4"}};
  for (std::size_t k = 0; k < rows; ++k) {
    log.time_s.push_back(jittered ? (k == 0 ? 0.0 : log.time_s.back() + random.Uniform(19e-6, 21e-6))
                                  : static_cast<double>(k) / 50e3);
    log.i_w_A.push_back(random.Normal(200, 50));
    log.u_arc_V.push_back(random.Uniform(1, 40));
  }
  return log;
}

double MedianOfSteps(const std::vector<double>& t) {
  std::vector<double> steps;
  for (std::size_t k = 1; k < t.size(); ++k) steps.push_back(t[k] - t[k - 1]);
  std::sort(steps.begin(), steps.end());
  return steps[steps.size() / 2];
}

TEST_F(WeldLogFile, StreamsALongFileToTheSameLogAsTheTextInMemory) {
  for (const bool jittered : {true, false}) {
    const WeldLog written = LongLog(60000, jittered);
    const std::string path = PathOf(jittered ? "jittered.csv" : "regular.csv");
    WriteWeldLog(path, written);
    ASSERT_GT(std::filesystem::file_size(path), 4u << 18);  // several buffers
    const WeldLog streamed = ReadWeldLog(path);
    const WeldLog in_memory = ParseWeldLog(ReadFile(path), path);
    // Times to TimeColumn::kTimeResolution of a step, as the writer keeps
    // them; the rest bit for bit.
    ASSERT_EQ(streamed.time_s.size(), written.time_s.size());
    for (std::size_t k = 0; k < written.size(); ++k) {
      ASSERT_NEAR(streamed.time_s[k], written.time_s[k], TimeColumn::kTimeResolution * 19e-6) << k;
    }
    EXPECT_EQ(streamed.i_w_A, written.i_w_A);
    EXPECT_EQ(streamed.u_arc_V, written.u_arc_V);
    EXPECT_EQ(streamed.metadata, written.metadata);
    EXPECT_EQ(in_memory.time_s, streamed.time_s);
    // The median step exactly, as a sort of all steps gives it.
    EXPECT_EQ(streamed.sample_time_s, MedianOfSteps(streamed.time_s.ToVector()));
    EXPECT_EQ(in_memory.sample_time_jitter_s, streamed.sample_time_jitter_s);
  }
}

TEST_F(WeldLogFile, NamesTheLineOfABadRowFarIntoAStreamedFile) {
  std::string text = FormatWeldLog(LongLog(30000, false));
  // Row 20000 is line 20002 (metadata, header); spoil its current.
  std::size_t at = 0;
  for (int line = 1; line < 20002; ++line) at = text.find('\n', at) + 1;
  const std::size_t comma = text.find(',', at);
  text.replace(comma + 1, 1, "?");
  const std::string path = PathOf("spoilt.csv");
  WriteFileAtomically(path, text);
  EXPECT_THROW(
      {
        try {
          ReadWeldLog(path);
        } catch (const InputError& error) {
          EXPECT_THAT(error.what(), StartsWith(path + ":20002:"));
          throw;
        }
      },
      InputError);
}

TEST_F(WeldLogFile, ReadsALineLongerThanTheBuffer) {
  const std::string note(600000, 'x');
  const std::string path = PathOf("long-note.csv");
  WriteFileAtomically(path, "# note: " + note + "\nt_s,i_w_A,u_arc_V\n0,1,2\n1,3,4\n");
  const WeldLog log = ReadWeldLog(path);
  EXPECT_EQ(log.Metadata("note"), note);
  EXPECT_THAT(log.i_w_A, ElementsAre(1.0, 3.0));
}

TEST_F(WeldLogFile, RefusesAMissingOrEmptyFile) {
  EXPECT_THROW(ReadWeldLog(PathOf("absent.csv")), InputError);
  const std::string empty = PathOf("empty.csv");
  WriteFileAtomically(empty, "");
  EXPECT_THROW(ReadWeldLog(empty), InputError);
}

TEST_F(WeldLogFile, RefusesAFifoADeviceAndADirectoryWithoutBlocking) {
  const std::string fifo = PathOf("no-writer.fifo");
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // With no writer, a blocking open() would never return.
  EXPECT_THAT(testing::InputErrorOf([&] { ReadWeldLog(fifo); }), AllOf(StartsWith(fifo + ": "), HasSubstr("FIFO")));
  std::filesystem::remove(fifo);
  EXPECT_THAT(testing::InputErrorOf([] { ReadWeldLog("/dev/null"); }), HasSubstr("character device"));
  EXPECT_THAT(testing::InputErrorOf([&] { ReadWeldLog(directory_.string()); }), HasSubstr("directory"));
}

}  // namespace
}  // namespace gmaw
