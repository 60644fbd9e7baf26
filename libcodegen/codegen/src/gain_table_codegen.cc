#include "gmaw/codegen/gain_table_codegen.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "gmaw/codegen/version.h"
#include "gmaw/core/errors.h"
#include "gmaw/core/output_manifest.h"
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

// `path` with every symbolic link resolved (as far as it exists), which
// must lie inside the firmware tree `root` (itself resolved): a template
// or a generated/ that links out of the tree would read or replace a file
// elsewhere. Throws InputError naming both otherwise.
fs::path InsideFirmwareTree(const fs::path& root, const fs::path& path) {
  std::error_code error;
  fs::path target = path;
  // A link whose target does not exist (yet) is followed by hand:
  // weakly_canonical keeps it as it is.
  for (int links = 0; fs::is_symlink(target, error) && links < 40; ++links) {
    const fs::path next = fs::read_symlink(target, error);
    if (error) break;
    target = next.is_absolute() ? next : target.parent_path() / next;
  }
  const fs::path resolved = fs::weakly_canonical(target, error);
  if (error) {
    throw InputError(path.string() + ": cannot resolve: " + error.message());
  }
  const auto [in_root, in_path] =
      std::mismatch(root.begin(), root.end(), resolved.begin(), resolved.end());
  if (in_root != root.end()) {
    throw InputError(path.string() + ": resolves to " + resolved.string() +
                     ", outside the firmware tree " + root.string() +
                     " (a symbolic link out of the tree): refused");
  }
  return resolved;
}

fs::path FirmwareRoot(const std::string& firmware_dir) {
  std::error_code error;
  const fs::path root = fs::canonical(firmware_dir, error);
  if (error || !fs::is_directory(root)) {
    throw InputError(firmware_dir + ": not a firmware directory" +
                     (error ? ": " + error.message() : std::string()));
  }
  return root;
}

}  // namespace

std::string DefaultFirmwareDir() {
  // An installed tool (<prefix>/bin beside <prefix>/share/gmaw) has no
  // tree of its own to write: its template is package data.
  std::error_code error;
  const fs::path executable = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path share = executable.parent_path().parent_path() / "share" / "gmaw";
    if (fs::exists(share / "firmware_template" / "templates", error) &&
        fs::weakly_canonical(share / "firmware_template", error) !=
            fs::weakly_canonical(GMAW_DEFAULT_FIRMWARE_DIR, error)) {
      return {};
    }
  }
  return GMAW_DEFAULT_FIRMWARE_DIR;
}

std::string GainTableHeaderPath(const std::string& firmware_dir) {
  return (fs::path(firmware_dir) / "generated" / "gain_table.hpp").string();
}

bool CodegenOptions::IsValid(std::string* error) const {
  std::string reason;
  if (design_path.empty()) {
    reason = "no design.json given";
  } else if (firmware_dir.empty()) {
    reason = "no firmware directory given";
  }
  if (error != nullptr) *error = reason;
  return reason.empty();
}

CodegenSummary GenerateGainTable(const CodegenOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("GenerateGainTable: " + error);

  CodegenSummary summary;
  summary.header_path = GainTableHeaderPath(options.firmware_dir);
  // A design.json from a pipeline's output folder must be of the run the
  // folder's manifest lists (output_manifest.h).
  try {
    CheckAgainstOutputManifest(options.design_path);
  } catch (const UnusableResult& mixed) {
    summary.status = CodegenStatus::kRefused;
    summary.message = std::string(mixed.what()) + "; no gain table written";
    return summary;
  }
  GainTableSource source = ReadGainTableSource(options.design_path);
  if (options.excitation_build()) {
    if (options.excitation_kind != "prbs")
      throw InputError("--excitation " + options.excitation_kind +
                       ": the firmware's excitation build runs a PRBS (--excitation prbs)");
    ExcitationOptions prbs = options.excitation.options;
    prbs.kind = ExcitationKind::kPrbs;
    source.excitation = MakePrbsExcitationConfig(
        prbs, source.controller.control_rate_Hz, options.excitation.seed,
        options.excitation.duration_s, source.controller.e_w_min_V, source.controller.e_w_max_V);
  }
  if (!source.controller_difference.empty()) {
    summary.status = CodegenStatus::kRefused;
    summary.message = options.design_path + ": " + source.controller_difference +
                      "; no gain table written (run gmaw-design again)";
    return summary;
  }
  if (source.schedule && !source.schedule->meets_spec && !options.allow_miss) {
    summary.status = CodegenStatus::kRefused;
    summary.message = options.design_path + ": the gain schedule misses its spec: " +
                      source.schedule->miss +
                      "; no gain table written (--allow-miss writes it anyway)";
    return summary;
  }
  if (!source.meets_spec && !options.allow_miss) {
    summary.status = CodegenStatus::kRefused;
    summary.message = options.design_path +
                      ": the design misses its spec (meets_spec false); no gain table "
                      "written (--allow-miss writes it anyway)";
    return summary;
  }
  // The machine: the design's ($.machine), or the one named here, which
  // must then be the same; with neither, the template's board at the
  // design's rate.
  MachineDescription machine =
      source.machine ? *source.machine : TemplateMachine(source.controller.control_rate_Hz);
  if (!options.machine_path.empty()) {
    const MachineDescription named = ReadMachineDescription(options.machine_path);
    if (source.machine && MachineDescriptionJson(named) != MachineDescriptionJson(*source.machine)) {
      throw InputError(options.machine_path + ": not the machine " + options.design_path +
                       " was designed for ($.machine.values: " + source.machine->name +
                       "); design again with --machine " + options.machine_path);
    }
    machine = named;
  }
  summary.machine_name = machine.name;
  if (const std::string refusal = GainTableRefusal(source, machine); !refusal.empty()) {
    summary.status = CodegenStatus::kRefused;
    summary.message = options.design_path + ": " + refusal;
    return summary;
  }

  // Every file read or written is inside the firmware tree, links resolved.
  const fs::path root = FirmwareRoot(options.firmware_dir);
  const std::string template_path = TemplatePath(options.firmware_dir);
  InsideFirmwareTree(root, template_path);
  InsideFirmwareTree(root, fs::path(summary.header_path).parent_path());
  InsideFirmwareTree(root, summary.header_path);
  const std::string header = RenderTemplate(
      ReadFile(template_path),
      GainTableValues(source, machine, std::string("gmaw-codegen ") + ToolchainVersion()),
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
