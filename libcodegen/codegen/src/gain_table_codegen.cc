#include "gmaw/codegen/gain_table_codegen.h"

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "gmaw/codegen/version.h"
#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"

namespace gmaw {
namespace {

namespace fs = std::filesystem;

std::string TemplatePath(const std::string& firmware_dir) {
  return (fs::path(firmware_dir) / "templates" / "gain_table.hpp.in").string();
}

// 1-based number of the first line where `a` and `b` differ.
std::size_t FirstDifferingLine(const std::string& a, const std::string& b) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < a.size() && i < b.size() && a[i] == b[i]; ++i) {
    if (a[i] == '\n') ++line;
  }
  return line;
}

}  // namespace

std::string DefaultFirmwareDir() { return GMAW_DEFAULT_FIRMWARE_DIR; }

std::string GainTableHeaderPath(const std::string& firmware_dir) {
  return (fs::path(firmware_dir) / "generated" / "gain_table.hpp").string();
}

bool CodegenOptions::IsValid(std::string* error) const {
  std::string reason;
  if (design_path.empty()) {
    reason = "no design.json given";
  } else if (firmware_dir.empty()) {
    reason = "no firmware directory given";
  } else if (!(std::isfinite(power_stage.full_duty_e_w_V) && power_stage.full_duty_e_w_V > 0)) {
    reason = "full-duty E_W must be positive, is " + std::to_string(power_stage.full_duty_e_w_V);
  } else if (!(power_stage.max_duty > 0 && power_stage.max_duty <= 1)) {
    reason = "max duty must be in (0, 1], is " + std::to_string(power_stage.max_duty);
  } else if (power_stage.pwm_timer_clock_Hz == 0) {
    reason = "the PWM timer's clock must be positive";
  }
  if (error != nullptr) *error = reason;
  return reason.empty();
}

CodegenSummary GenerateGainTable(const CodegenOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("GenerateGainTable: " + error);

  CodegenSummary summary;
  summary.header_path = GainTableHeaderPath(options.firmware_dir);
  const GainTableSource source = ReadGainTableSource(options.design_path);
  if (!source.meets_spec && !options.allow_miss) {
    summary.status = CodegenStatus::kRefused;
    summary.message = options.design_path +
                      ": the design misses its spec (meets_spec false); no gain table "
                      "written (--allow-miss writes it anyway)";
    return summary;
  }
  if (const std::string refusal = GainTableRefusal(source, options.power_stage);
      !refusal.empty()) {
    summary.status = CodegenStatus::kRefused;
    summary.message = options.design_path + ": " + refusal;
    return summary;
  }

  const std::string template_path = TemplatePath(options.firmware_dir);
  const std::string header = RenderTemplate(
      ReadFile(template_path),
      GainTableValues(source, options.power_stage, std::string("gmaw-codegen ") + ToolchainVersion()),
      template_path);

  std::error_code ignored;
  const bool exists = fs::is_regular_file(summary.header_path, ignored);
  const std::string present = exists ? ReadFile(summary.header_path) : std::string();
  if (options.check) {
    if (exists && present == header) {
      summary.status = CodegenStatus::kUpToDate;
      summary.message = summary.header_path + " matches " + options.design_path;
    } else {
      summary.status = CodegenStatus::kStale;
      summary.message =
          exists ? summary.header_path + ":" +
                       std::to_string(FirstDifferingLine(present, header)) +
                       ": differs from what " + options.design_path + " gives"
                 : summary.header_path + ": missing";
      summary.message += " (regenerate with gmaw-codegen --design " + options.design_path + ")";
    }
    return summary;
  }
  if (exists && present == header) {
    summary.status = CodegenStatus::kUnchanged;
    summary.message = summary.header_path + " already matches " + options.design_path;
    return summary;
  }
  fs::create_directories(fs::path(summary.header_path).parent_path(), ignored);
  WriteFileAtomically(summary.header_path, header);
  summary.status = CodegenStatus::kWritten;
  summary.message = "wrote " + summary.header_path + " from " + options.design_path;
  return summary;
}

}  // namespace gmaw
