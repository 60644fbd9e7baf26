#pragma once
// gmaw-codegen's work as a library call: design.json in, the firmware's
// generated/gain_table.hpp out (or checked), rendered from the firmware
// tree's own template.
//
//   <firmware_dir>/templates/gain_table.hpp.in  ->  <firmware_dir>/generated/gain_table.hpp
//
// The header is written atomically (a temporary file renamed over it), so
// a failure leaves the previous one untouched; when its bytes would not
// change it is not rewritten at all, so the firmware's build sees nothing
// to rebuild. A design that missed its spec is refused unless allow_miss;
// one whose $.controller is not what its gains make under its spec is
// refused always (gain_table.h). The template, generated/ and the header
// are resolved (symbolic links followed) and must stay inside the
// firmware tree, or nothing is read or written (InputError).

#include <cstdint>
#include <optional>
#include <string>

#include "gmaw/codegen/gain_table.h"

namespace gmaw {

// The firmware template of the source tree this build of gmaw came from;
// empty for an installed gmaw (bin/ beside share/gmaw/firmware_template),
// whose template is package data, never written: give a copy of it.
std::string DefaultFirmwareDir();

// --excitation prbs: the firmware's excitation build (gain_table.h).
struct ExcitationRequest {
  ExcitationOptions options;  // kind prbs; E_0, amplitude, band
  std::uint64_t seed = 1;
  double duration_s = 2.0;
};

struct CodegenOptions {
  std::string design_path;
  std::string firmware_dir = DefaultFirmwareDir();
  // Write a table even when the design's meets_spec is false (its header
  // then says kDesignMeetsSpec = false).
  bool allow_miss = false;
  // Compare the header in the tree with what the design gives; write
  // nothing.
  bool check = false;
  // machine.json (model/machine.h): the board's scaling and trip and the
  // converter's limits written into the header. Default: the design's
  // $.machine; with neither, the firmware template's board at the
  // design's control rate. Named when the design has one, it must be
  // the same machine (InputError otherwise).
  std::string machine_path;
  // --excitation prbs: the excitation build instead of the controller
  // ("": the controller), with the experiment's options.
  std::string excitation_kind;
  ExcitationRequest excitation;
  bool excitation_build() const { return !excitation_kind.empty(); }

  // False, with the reason in *error, unless design_path and firmware_dir
  // are set.
  bool IsValid(std::string* error) const;
};

enum class CodegenStatus {
  kWritten,    // the header was written (new or changed)
  kUnchanged,  // the header already held these bytes
  kUpToDate,   // check: the header matches the design
  kStale,      // check: the header is missing or differs from the design
  kRefused,    // the design missed its spec, or needs a duty the converter cannot give
};

struct CodegenSummary {
  CodegenStatus status = CodegenStatus::kRefused;
  std::string header_path;
  std::string message;  // one line for the user
  std::string machine_name;  // the machine the header is for

  // Written, unchanged or up to date.
  bool ok() const {
    return status == CodegenStatus::kWritten || status == CodegenStatus::kUnchanged ||
           status == CodegenStatus::kUpToDate;
  }
};

// The header's path for a firmware tree.
std::string GainTableHeaderPath(const std::string& firmware_dir);

// Throws std::invalid_argument for options that are not IsValid, and
// InputError (file and line, or JSON path) for a design, template or
// header that cannot be read or written.
CodegenSummary GenerateGainTable(const CodegenOptions& options);

}  // namespace gmaw
