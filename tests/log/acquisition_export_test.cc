// Weld logs as acquisition systems write them: an oscilloscope's or a
// monitor's lines before the header, names with units in their usual
// spellings, time from the sample rate, a constant E_W, and the refusals of
// a mapping that contradicts itself or gives values no weld has. Each
// export is written here from one simulated weld, in the style of a
// vendor, and must read to the same samples.

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fuzz/weld_log_fuzz_check.h"
#include "gmaw/core/errors.h"
#include "gmaw/log/weld_log.h"
#include "testing/input_error.h"
#include "testing/synthetic_weld_log.h"

namespace gmaw {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Pair;
using ::testing::Contains;

// The exports print nine significant digits: a relative error of 5e-9 of
// each value, and of a 20-ms log's time.
constexpr double kPrintedTolerance = 1e-8;

const WeldLog& Weld() {
  static const WeldLog log = [] {
    testing::SyntheticWeldOptions options;
    options.rate_Hz = 100e3;
    options.duration_s = 0.02;
    options.current_noise_sd_A = 3;
    options.voltage_noise_sd_V = 0.3;
    return testing::MakeSyntheticWeldLog(options).log;
  }();
  return log;
}

std::string Printed(double value, const char* format = "%.9g") {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// The weld's rows, each value through `scale` to the unit of its column.
std::string Rows(char delimiter, bool decimal_comma, double time_factor, double current_factor,
                 bool with_time = true, const char* time_format = "%.9g") {
  const WeldLog& w = Weld();
  std::string rows;
  const auto cell = [&](double v, const char* format) {
    std::string text = Printed(v, format);
    if (decimal_comma) {
      for (char& c : text) c = c == '.' ? ',' : c;
    }
    return text;
  };
  for (std::size_t k = 0; k < w.size(); ++k) {
    if (with_time) rows += cell(w.time_s[k] / time_factor, time_format) + delimiter;
    rows += cell(w.i_w_A[k] / current_factor, "%.9g") + delimiter +
            cell(w.u_arc_V[k], "%.9g") + "\r\n";
  }
  return rows;
}

void ExpectSameSamples(const WeldLog& read) {
  const WeldLog& w = Weld();
  ASSERT_EQ(read.size(), w.size());
  for (std::size_t k = 0; k < w.size(); k += 97) {
    EXPECT_NEAR(read.time_s[k], w.time_s[k], kPrintedTolerance * 0.02) << k;
    EXPECT_NEAR(read.i_w_A[k], w.i_w_A[k], kPrintedTolerance * std::abs(w.i_w_A[k])) << k;
    EXPECT_NEAR(read.u_arc_V[k], w.u_arc_V[k], kPrintedTolerance * std::abs(w.u_arc_V[k])) << k;
  }
  EXPECT_NEAR(read.rate_Hz, 100e3, 1.0);
}

std::string ExportErrorOf(const std::string& text, const LogReadOptions& options) {
  return testing::InputErrorOf([&] { ParseWeldLog(text, "export.csv", options); });
}

LogReadOptions Checked() {
  LogReadOptions options;
  options.check_welding_ranges = true;
  return options;
}

TEST(AcquisitionExport, AnOscilloscopesExportWithItsSettingsBeforeTheHeaderReadsToTheSameSamples) {
  const std::string text = "Model,MDO3024\r\nFirmware Version,1.26\r\n\r\nWaveform Type,ANALOG\r\n"
                           "Point Format,Y\r\nHorizontal Units,s\r\nSample Interval,1e-05\r\n"
                           "Record Length," + std::to_string(Weld().size()) +
                           "\r\nGating,0.0% to 100.0%\r\n\r\nTIME,CH1,CH2\r\n" +
                           Rows(',', false, 1.0, 1.0);
  LogReadOptions options = Checked();
  options.ParseColumnsFlag("time=TIME,iw=CH1,uarc=CH2");
  const WeldLog log = ParseWeldLog(text, "tek.csv", options);
  ExpectSameSamples(log);
  EXPECT_THAT(log.metadata, Contains(Pair("Model", "MDO3024")));
  EXPECT_THAT(log.metadata, Contains(Pair("Sample Interval", "1e-05")));
}

TEST(AcquisitionExport, AnInstrumentsHeaderReadInPiecesGivesWhatItGivesReadWhole) {
  // The header is found only once the row after it has arrived: read in
  // pieces of 1 to 16 bytes, the reader must wait for it, not guess.
  const std::string rows = Rows(',', false, 1.0, 1.0).substr(0, 2000);
  const std::string text = "Model,MDO3024\nSample Interval,1e-05\n\n\"Waveform Data\"\n"
                           "Time [s],Current [A],Voltage [V]\n" +
                           rows.substr(0, rows.rfind('\n') + 1);
  EXPECT_EQ(fuzz::CheckWeldLogBytes(text, {}), "");
  EXPECT_EQ(fuzz::CheckWeldLogBytes("\xEF\xBB\xBF" + text, {}), "");
}

TEST(AcquisitionExport, AGermanRecordersQuotedExportInMillisecondsReadsToTheSameSamples) {
  const std::string text = "\"Model\";\"DL850E\"\n\"Comment\";\"Naht 3\"\n\n\"Waveform Data\"\n"
                           "\"Time [ms]\";\"Current [A]\";\"U [V]\"\n" +
                           Rows(';', true, 1e-3, 1.0);
  ExpectSameSamples(ParseWeldLog(text, "yokogawa.csv", Checked()));
}

TEST(AcquisitionExport, ALabViewExportInMicrosecondsAndKiloamperesReadsToTheSameSamples) {
  const std::string text =
      "LabVIEW Measurement\t\nWriter_Version\t2\nReader_Version\t2\nSeparator\tTab\n"
      "Decimal_Separator\t.\n***End_of_Header***\t\n\nt/us\tI (kA)\tVoltage/V\n" +
      Rows('\t', false, 1e-6, 1e3);
  ExpectSameSamples(ParseWeldLog(text, "labview.lvm", Checked()));
}

TEST(AcquisitionExport, AMonitorsExportWithoutTimeReadsToTheSameSamplesAtTheRateGiven) {
  const std::string text = "Device,WeldMonitor 3\nRate,100 kHz\n\n\"Weld Current (A)\",\"Arc Voltage (V)\"\n" +
                           Rows(',', false, 1.0, 1.0, /*with_time=*/false);
  LogReadOptions options = Checked();
  EXPECT_THAT(ExportErrorOf(text, options), AllOf(HasSubstr("no time column"), HasSubstr("--rate-Hz")));
  options.rate_Hz = 100e3;
  ExpectSameSamples(ParseWeldLog(text, "monitor.csv", options));
}

TEST(AcquisitionExport, RecognisesEachSignalsUsualNamesWithTheirUnits) {
  struct Case {
    const char* header;
    double time_s, current_A, voltage_V;
  };
  for (const Case& c : {Case{"Time [ms],Current [A],Voltage [V]", 1e-3, 1, 1},
                        Case{"Time(s),I (kA),U [V]", 1, 1e3, 1},
                        Case{"t/us,Current/A,Voltage/V", 1e-6, 1, 1},
                        Case{"\"Time [s]\",\"I_W [kA]\",\"u_arc [kV]\"", 1, 1e3, 1e3},
                        Case{"Time sec,Welding Current A,Arc Voltage V", 1, 1, 1},
                        Case{"t_ms,i_w_A,u_arc_V", 1e-3, 1, 1}}) {
    const std::string text = std::string(c.header) + "\n10,0.2,0.03\n20,0.2,0.03\n";
    const WeldLog log = ParseWeldLog(text, "weld.csv");
    EXPECT_DOUBLE_EQ(log.time_s[1], 20 * c.time_s) << c.header;
    // The signals are kept in float32 (sample_column.h).
    EXPECT_FLOAT_EQ(log.i_w_A[0], 0.2 * c.current_A) << c.header;
    EXPECT_FLOAT_EQ(log.u_arc_V[0], 0.03 * c.voltage_V) << c.header;
  }
  const WeldLog ew = ParseWeldLog("Time [s],Source Voltage [V],I [A],U [V]\n0,21,1,2\n1,22,1,2\n",
                                  "weld.csv");
  EXPECT_DOUBLE_EQ(ew.e_w_V[1], 22.0);
}

TEST(AcquisitionExport, UsesANameWithoutAUnitOnlyWhenUnitsGivesIt) {
  const std::string text = "Time,Current,Voltage\n0,100,20\n1,101,21\n";
  EXPECT_THAT(ExportErrorOf(text, {}), AllOf(HasSubstr("no time column"),
                                       HasSubstr("'Time' names it but carries no unit")));
  LogReadOptions options;
  options.ParseUnitsFlag("time=ms,iw=A,uarc=V");
  EXPECT_DOUBLE_EQ(ParseWeldLog(text, "weld.csv", options).time_s[1], 1e-3);
}

TEST(AcquisitionExport, RefusesUnitsThatContradictTheHeader) {
  LogReadOptions options;
  options.ParseUnitsFlag("time=s");
  EXPECT_THAT(ExportErrorOf("Time [ms],I [A],U [V]\n0,1,2\n1,1,2\n", options),
              AllOf(HasSubstr("export.csv:1:"), HasSubstr("'Time [ms]' is in ms by its name"),
                    HasSubstr("--units time=s says otherwise")));
}

TEST(AcquisitionExport, RebuildsTimeThatRepeatsFromTheRateAndSaysSoWhenNotGiven) {
  // %.2e at 100 kHz: 1.00e-02, 1.00e-02, ... after 10 ms.
  const std::string text = "t_s,i_w_A,u_arc_V\n" + Rows(',', false, 1.0, 1.0, true, "%.2e");
  const std::string error = ExportErrorOf(text, Checked());
  EXPECT_THAT(error, AllOf(HasSubstr("time does not increase"), HasSubstr("--rate-Hz")));
  LogReadOptions options = Checked();
  options.rate_Hz = 100e3;
  ExpectSameSamples(ParseWeldLog(text, "weld.csv", options));
  options.rate_Hz = 50e3;
  EXPECT_THAT(ExportErrorOf(text, options), HasSubstr("differ by more than 2 %"));
}

TEST(AcquisitionExport, HoldsASourceVoltageGivenAsConstantAndRefusesItBesideAColumn) {
  LogReadOptions options;
  options.require_source_voltage = true;
  options.constant_source_voltage_V = 22;
  const WeldLog log = ParseWeldLog("t_s,i_w_A,u_arc_V\n0,1,2\n1,1,2\n", "weld.csv", options);
  EXPECT_THAT(log.e_w_V, ::testing::ElementsAre(22.0, 22.0));
  EXPECT_THAT(ExportErrorOf("t_s,e_w_V,i_w_A,u_arc_V\n0,21,1,2\n1,21,1,2\n", options),
              HasSubstr("--e-w-V 22 is for a log without a source voltage column"));
  options.constant_source_voltage_V = 250;
  EXPECT_THAT(ExportErrorOf("t_s,i_w_A,u_arc_V\n0,1,2\n1,1,2\n", options),
              HasSubstr("--e-w-V: 250 V is outside the accepted range (0, 200] V"));
}

TEST(AcquisitionExport, RefusesValuesNoWeldHasNamingTheColumnAndTheLikelyUnitMistake) {
  const std::string ms_as_s = "t_s,i_w_A,u_arc_V\n" + Rows(',', false, 1e-3, 1.0);
  EXPECT_THAT(ExportErrorOf(ms_as_s, Checked()),
              AllOf(HasSubstr("column 't_s'"), HasSubstr("sample rate of 100 Hz"),
                    HasSubstr("time in ms read as s")));
  const std::string amperes_as_kA = "t_s,i_w_kA,u_arc_V\n" + Rows(',', false, 1.0, 1.0);
  EXPECT_THAT(ExportErrorOf(amperes_as_kA, Checked()),
              AllOf(HasSubstr("column 'i_w_kA'"), HasSubstr("beyond the 2 kA"),
                    HasSubstr("in A, not kA")));
  const std::string kA_as_A = "t_s,i_w_A,u_arc_V\n" + Rows(',', false, 1.0, 1e3);
  EXPECT_THAT(ExportErrorOf(kA_as_A, Checked()),
              AllOf(HasSubstr("column 'i_w_A'"), HasSubstr("kA read as A")));
  EXPECT_THAT(ExportErrorOf("t_s,i_w_A,u_arc_V\n0,100,2000\n1e-5,100,2000\n", Checked()),
              AllOf(HasSubstr("column 'u_arc_V'"), HasSubstr("2000 V"), HasSubstr("mV")));
}

}  // namespace
}  // namespace gmaw
