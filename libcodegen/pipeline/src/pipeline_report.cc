#include "pipeline_report.h"

#include <cmath>
#include <filesystem>

#include "gmaw/codegen/version.h"
#include "gmaw/design/design_report.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/report/html_report.h"
#include "gmaw/ident/identification_report.h"
#include "gmaw/core/json_file.h"
#include "gmaw/core/number_text.h"

namespace gmaw::pipeline {
namespace {

std::string Format(double value, const char* format = "%.4g") {
  return std::isfinite(value) ? FormatDouble(format, value) : "-";
}

// The paper's table Id_results, for the identified parameters.
struct PaperValue {
  const char* name;
  double value;
};
constexpr PaperValue kPaperModel[] = {{"R1_ohm", 0.010},   {"R2_ohm", 0.010},
                                      {"C_F", 2.0},        {"R_arc_ohm", 0.088},
                                      {"E_ac_V", 11.0}};

std::string PaperValueOf(const std::string& name) {
  for (const PaperValue& paper : kPaperModel) {
    if (name == paper.name) return Format(paper.value);
  }
  return "-";
}

// The measures of the paper's tables 7 and 9, in their order.
struct MetricRow {
  const char* label;
  double WeldMetrics::*field;
  const char* format;
};
constexpr MetricRow kMetricRows[] = {
    {"dI/dt short circuit (A/ms)", &WeldMetrics::didt_sc_A_per_ms, "%.1f"},
    {"dI/dt arc (A/ms, magnitude)", &WeldMetrics::didt_arc_A_per_ms, "%.1f"},
    {"I effective (A)", &WeldMetrics::i_rms_A, "%.1f"},
    {"V effective (V)", &WeldMetrics::u_rms_V, "%.1f"},
    {"I peak, mean per cycle (A)", &WeldMetrics::i_peak_mean_A, "%.1f"},
    {"V peak, mean per cycle (V)", &WeldMetrics::u_peak_mean_V, "%.1f"},
    {"arc time, mean (ms)", &WeldMetrics::t_arc_mean_ms, "%.2f"},
    {"arc time, sd (ms)", &WeldMetrics::t_arc_sd_ms, "%.2f"},
    {"short-circuit time, mean (ms)", &WeldMetrics::t_sc_mean_ms, "%.2f"},
    {"short-circuit time, sd (ms)", &WeldMetrics::t_sc_sd_ms, "%.2f"},
    {"short circuits per second", &WeldMetrics::sc_rate_per_s, "%.1f"},
    {"IVcc", &WeldMetrics::ivcc, "%.3f"},
};

// The steps' times are the progress lines' (stderr), not the report's:
// the same inputs give the same report, byte for byte.
void AddSteps(HtmlReport& report, const PipelineRun& run) {
  std::vector<std::vector<std::string>> rows;
  for (const PipelineStep& step : run.steps) {
    rows.push_back({step.name, step.exit_status == 0 ? "done" : "failed", step.message});
  }
  report.AddTable({"step", "status", "result"}, rows, "The run");
}

void AddData(HtmlReport& report, const PipelineRun& run) {
  report.AddHeading("The weld logs");
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k = 0; k < run.logs.size(); ++k) {
    const WeldLog& log = run.logs[k];
    rows.push_back({log.path, std::to_string(log.size()), Format(log.rate_Hz, "%.0f"),
                    Format(log.sample_time_jitter_s * 1e9, "%.3g"), std::to_string(log.gaps.size()),
                    std::to_string(run.measured[k].cycles),
                    std::to_string(log.current_saturated.size()),
                    std::to_string(log.voltage_saturated.size())});
    if (!log.current_saturated.empty() || !log.voltage_saturated.empty()) {
      report.AddWarning(log.path + ": " + std::to_string(log.current_saturated.size()) +
                        " current and " + std::to_string(log.voltage_saturated.size()) +
                        " voltage samples sit at the ADC's full scale; identification leaves "
                        "them out.");
    }
  }
  report.AddTable({"log", "samples", "rate (Hz)", "step jitter (ns)", "gaps", "cycles",
                   "current at full scale", "voltage at full scale"},
                  rows);
}

void AddModel(HtmlReport& report, const PipelineRun& run) {
  report.AddHeading("The identified model");
  const ModelIdentification& identification = run.identification.identification;
  report.AddParagraph(
      "Output-error prediction-error identification (the paper's Problem 1) of each phase "
      "over all its segments at once, with L = " + Format(identification.model.known.L_H * 1e6) +
      " uH and R_L = " + Format(identification.model.known.RL_ohm) +
      " ohm known. Intervals are 95 % from the Jacobian at the optimum with the noise "
      "variance estimated from the residuals.");
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> warnings;
  for (const Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    const PhaseIdentification& result = identification.phase(phase);
    for (const ParameterEstimate& parameter : result.parameters) {
      rows.push_back({PhaseName(phase), parameter.name, Format(parameter.value),
                      Format(parameter.std_error, "%.2g"),
                      "[" + Format(parameter.ci95_low) + ", " + Format(parameter.ci95_high) + "]",
                      Format(100 * parameter.relative_std_error, "%.2g"),
                      PaperValueOf(parameter.name)});
    }
    for (const std::string& warning : result.warnings) {
      warnings.push_back(std::string(PhaseName(phase)) + ": " + warning);
    }
  }
  report.AddTable({"phase", "parameter", "estimate", "std error", "95 % interval",
                   "relative sd (%)", "paper (Id_results)"},
                  rows, "Parameters (the paper's table Id_results beside them)");
  for (const std::string& warning : warnings) report.AddWarning(warning);
  report.Append(IdentificationReport(run.identification, run.logs, IdentificationOptions{}));
}

void AddMetrics(HtmlReport& report, const PipelineRun& run) {
  report.AddHeading("Weld performance: measured, open loop and closed loop");
  report.AddParagraph(
      "The measures of the paper's tables 7 and 9 on the given logs, on the identified "
      "model simulated in open loop at the logs' mean E_W, and on the same model in the "
      "switched closed loop under the new firmware table (the paper's spec: +60 and -20 A/ms).");
  std::vector<std::string> header = {"measure"};
  std::vector<const WeldMetrics*> columns;
  for (const WeldMetrics& measured : run.measured) {
    header.push_back("measured: " + std::filesystem::path(measured.path).filename().string());
    columns.push_back(&measured);
  }
  header.push_back("open loop (simulated)");
  columns.push_back(&run.open_loop_metrics);
  header.push_back("closed loop (simulated)");
  columns.push_back(&run.closed_loop_metrics);
  std::vector<std::vector<std::string>> rows;
  for (const MetricRow& metric : kMetricRows) {
    std::vector<std::string> row = {metric.label};
    for (const WeldMetrics* column : columns) row.push_back(Format(column->*metric.field, metric.format));
    rows.push_back(row);
  }
  std::vector<std::string> cycles = {"cycles"};
  for (const WeldMetrics* column : columns) cycles.push_back(std::to_string(column->cycles));
  rows.push_back(cycles);
  report.AddTable(header, rows);
  if (run.closed_loop) {
    const ClosedLoopResults& results = run.closed_loop->results;
    report.AddParagraph(
        "Closed-loop dI/dt error against the target: short circuit " +
        Format(100 * results.short_circuit.didt_error, "%+.2f") + " %, arc " +
        Format(100 * results.arc.didt_error, "%+.2f") + " %; time at the E_W limits " +
        Format(100 * results.fraction_at_limits, "%.2f") + " % of the control steps; peak current " +
        Format(results.peak_current_A, "%.0f") + " A.");
  }
}

// The machine the design was checked against and the firmware built for:
// the pipeline's --machine, or the firmware template's board.
void AddMachine(HtmlReport& report, const PipelineRun& run) {
  report.AddHeading("The machine");
  const double rate_Hz = run.design ? run.design->spec.control_rate_Hz : 100e3;
  const MachineDescription machine =
      run.options.machine ? *run.options.machine : TemplateMachine(rate_Hz);
  const std::string file =
      run.options.machine_path.empty() ? std::string("none: the firmware template's board")
                                       : run.options.machine_path;
  std::vector<std::vector<std::string>> rows = {
      {"name", machine.name},
      {"machine file", file},
      {"source L, R_L (the source and its cable)",
       Format(machine.source.L_H * 1e3, "%.4g") + " mH, " +
           Format(machine.source.RL_ohm * 1e3, "%.4g") + " mohm"},
      {"E_W = full-duty voltage x duty", Format(machine.full_duty_e_w_V, "%g") + " V x [" +
                                             Format(machine.duty_min, "%g") + ", " +
                                             Format(machine.duty_max, "%g") + "] = [" +
                                             Format(machine.e_w_min_V(), "%g") + ", " +
                                             Format(machine.e_w_max_V(), "%g") + "] V"},
      {"control rate, PWM rate", Format(machine.control_rate_Hz, "%g") + " Hz, " +
                                     Format(machine.pwm_rate_Hz, "%g") + " Hz"},
      {"current ADC", Format(machine.i_w.per_count, "%g") + " A/count, offset " +
                          Format(machine.i_w.offset_counts, "%g") + " counts"},
      {"voltage ADC", Format(machine.u_arc.per_count, "%g") + " V/count, offset " +
                          Format(machine.u_arc.offset_counts, "%g") + " counts"},
      {"overcurrent trip", Format(machine.overcurrent_trip_A, "%g") + " A"},
  };
  report.AddTable({"machine", "value"}, rows);
}

void AddFirmware(HtmlReport& report, const PipelineRun& run) {
  report.AddHeading("The firmware");
  const FirmwareBuild& firmware = run.firmware;
  auto size = [&](const char* key) {
    const auto found = firmware.sizes.find(key);
    return found == firmware.sizes.end() ? std::string("-") : std::to_string(found->second);
  };
  std::vector<std::vector<std::string>> rows = {
      {"flash (bytes, limit 32768)", size("flash_bytes")},
      {"RAM (bytes, limit 8192)", size("ram_bytes")},
      {"instructions per control step, mean", Format(firmware.instructions_per_step_mean, "%.1f")},
      {"instructions per control step, at most", Format(firmware.instructions_per_step_worst, "%.0f")},
      {"gain table sha256", Sha256Hex(run.gain_table)},
  };
  report.AddTable({"gmaw_fw.elf (STM32F407VET6)", "value"}, rows);
  // qemu_message says where the count came from, or why there is none.
  report.AddParagraph("Instructions, not cycles (QEMU counts instructions, not the "
                      "Cortex-M4F's pipeline and flash wait states): " + firmware.qemu_message + ".");
}

}  // namespace

void WriteMetrics(const std::string& path, const PipelineRun& run) {
  nlohmann::ordered_json json;
  json["schema"] = "gmaw-pipeline-metrics/1";
  json["measured"] = nlohmann::ordered_json::array();
  for (const WeldMetrics& measured : run.measured) json["measured"].push_back(WeldMetricsToJson(measured));
  json["open_loop_sim"] = WeldMetricsToJson(run.open_loop_metrics);
  json["closed_loop_sim"] = WeldMetricsToJson(run.closed_loop_metrics);
  if (run.closed_loop) json["closed_loop_results"] = ClosedLoopResultsToJson(run.closed_loop->results);
  WriteFileAtomically(path, DumpJson(json));
}

namespace {

// The first screen: the verdict, the gains per phase with their settling
// against the spec and their margins, and what the firmware build made.
void AddSummary(HtmlReport& report, const PipelineRun& run) {
  report.AddHeading("Summary");
  const bool done = !run.steps.empty() && run.steps.back().exit_status == 0;
  if (!done && !run.steps.empty()) {
    report.AddWarning("The run stopped at '" + run.steps.back().name + "': " +
                      run.steps.back().message);
  }
  if (run.design) AddDesignSummary(report, *run.design);
  const auto size = [&](const char* key) {
    const auto found = run.firmware.sizes.find(key);
    return found == run.firmware.sizes.end() ? std::string("-") : std::to_string(found->second);
  };
  if (!run.gain_table.empty()) {
    report.AddParagraph("Firmware: gmaw_fw.elf for " +
                        (run.machine_name.empty() ? std::string("the template's board")
                                                  : run.machine_name) +
                        ", flash " + size("flash_bytes") + " of 32768 bytes, RAM " +
                        size("ram_bytes") + " of 8192 bytes, " +
                        Format(run.firmware.instructions_per_step_worst, "%.0f") +
                        " instructions per control step at most; gain table sha256 " +
                        Sha256Hex(run.gain_table).substr(0, 16) + ".");
  }
}

}  // namespace

void WriteReport(const std::string& path, const PipelineRun& run) {
  HtmlReport report("gmaw: from weld log to firmware");
  report.AddParagraph(std::string("Made by gmaw-pipeline ") + ToolchainVersion() + " from " +
                      std::to_string(run.logs.size()) + " weld log(s) and the spec " +
                      run.options.spec_path + ".");
  AddSummary(report, run);
  AddSteps(report, run);
  AddMachine(report, run);
  AddData(report, run);
  AddModel(report, run);
  if (run.design) {
    report.AddHeading("The controller design");
    report.Append(DesignReport(*run.design, run.design_sources));
    if (run.vrft) AddVrftSection(report, *run.vrft, &*run.design, nullptr);
    if (run.schedule) AddScheduleSection(report, *run.schedule);
  }
  AddMetrics(report, run);
  AddFirmware(report, run);
  report.Write(path);
}

}  // namespace gmaw::pipeline
