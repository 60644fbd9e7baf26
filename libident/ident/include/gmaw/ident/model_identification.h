#pragma once
// From weld logs to the switched circuit model: both phases identified
// (phase_identification.h) from all logs at once, each log's phases found
// by phase_segmentation.h. What gmaw-ident does, for a C++ caller.

#include <cstddef>
#include <string>
#include <vector>

#include "gmaw/model/circuit_model.h"
#include "gmaw/ident/identification_options.h"
#include "gmaw/ident/phase_identification.h"
#include "gmaw/log/phase_segmentation.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {

// One log as the identification saw it.
struct IdentificationSource {
  std::string path;
  std::size_t samples = 0;
  double rate_Hz = 0;
  std::size_t short_circuits = 0;  // complete phases found
  std::size_t arcs = 0;
};

struct ModelIdentification {
  // The known values and the identified parameters of both phases (a phase
  // that is not usable keeps its equation-error start, or the defaults).
  CircuitModel model;
  PhaseIdentification short_circuit;
  PhaseIdentification arc;
  std::vector<IdentificationSource> sources;
  std::vector<std::vector<PhaseSegment>> segments;  // per log
  // Both phases together, as the paper reports them (table Id_results).
  double mse_current_A2 = 0;
  double mse_voltage_V2 = 0;
  double elapsed_s = 0;  // segmentation and both fits

  const PhaseIdentification& phase(Phase p) const {
    return p == Phase::kShortCircuit ? short_circuit : arc;
  }
  // Both phases converged.
  bool IsUsable() const {
    return short_circuit.summary.IsUsable() && arc.summary.IsUsable();
  }
  // Why not, naming the phase ("short circuit: ..."); empty when usable.
  std::string UnusableReason() const;
};

// Segments every log and identifies both phases. Throws InputError naming
// the log when it has no complete short circuit or no complete arc (with
// the threshold and the joint-voltage range seen), and
// std::invalid_argument for invalid options or known values (L_H, RL_ohm
// finite and positive). A phase that does not converge or has too few
// segments comes back with its summary saying so.
ModelIdentification IdentifyModel(const std::vector<WeldLog>& logs,
                                  const SourceParameters& known,
                                  const IdentificationOptions& options);

// A model scored on a log it was not fitted on: each segment simulated
// from E_W with its initial current chosen as in the fit (estimated, or
// the measured sample), the same samples left out.
struct ModelValidation {
  IdentificationSource source;
  FitStatistics short_circuit;
  FitStatistics arc;
  double mse_current_A2 = 0;  // both phases
  double mse_voltage_V2 = 0;
};

// Throws InputError as IdentifyModel does for a log without both phases.
ModelValidation ValidateModel(const CircuitModel& model, const WeldLog& log,
                              const IdentificationOptions& options);

}  // namespace gmaw
