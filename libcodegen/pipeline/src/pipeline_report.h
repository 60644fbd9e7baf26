#pragma once
// What a pipeline run has made so far, and the files made from it:
// metrics.json and report.html.

#include <optional>
#include <string>
#include <vector>

#include "gmaw/pipeline/pipeline.h"
#include "gmaw/design/closed_loop_simulation.h"
#include "gmaw/design/controller_design.h"
#include "gmaw/design/design_file.h"
#include "gmaw/design/schedule_design.h"
#include "gmaw/design/vrft_design.h"
#include "gmaw/ident/identification_run.h"
#include "gmaw/log/weld_log.h"
#include "gmaw/log/weld_metrics.h"
#include "pipeline_steps.h"

namespace gmaw::pipeline {

struct PipelineRun {
  PipelineOptions options;
  std::vector<PipelineStep> steps;
  std::vector<WeldLog> logs;
  std::vector<WeldMetrics> measured;
  IdentificationResult identification;
  std::optional<ControllerDesign> design;
  std::optional<VrftDesign> vrft;  // --method vrft
  // Logs at several set-points: the gain schedule (`design` is its top
  // level, the grid point nearest the family's centre).
  std::optional<ScheduleDesign> schedule;
  DesignSources design_sources;
  std::string machine_name;  // the machine the gain table was generated for
  std::string staged_firmware;
  std::string gain_table;
  FirmwareBuild firmware;
  WeldLog open_loop;
  WeldMetrics open_loop_metrics;
  std::optional<ClosedLoopSimulation> closed_loop;
  WeldMetrics closed_loop_metrics;
};

// { "schema": "gmaw-pipeline-metrics/1", "measured": [...], "open_loop_sim":
//   {...}, "closed_loop_sim": {...} } with WeldMetricsToJson objects.
void WriteMetrics(const std::string& path, const PipelineRun& run);
void WriteReport(const std::string& path, const PipelineRun& run);

// Configures and builds a firmware tree with its own arm-none-eabi
// toolchain file into `binary_dir`, copies gmaw_fw.elf/.bin/.hex/.map and
// the size report into `artifacts_dir`, and measures the QEMU test image.
// Throws std::runtime_error with the end of the build's log on failure.
FirmwareBuild BuildFirmware(const std::string& firmware_dir, const std::string& binary_dir,
                            const std::string& artifacts_dir);

}  // namespace gmaw::pipeline
