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

// One log against the joint model, when more than one log is given
// (logs given together are assumed to share one model): the log fitted
// alone and the joint model scored on it, per phase, compared by a
// likelihood-ratio test on the residual sums of squares,
//   LR = N ln(SSE_joint / SSE_own)  ~  chi^2(p)   (p the phase's parameters)
// under "the log obeys the joint model" with white Gaussian noise. The log
// disagrees in a phase when LR's p-value is under kAgreementPValue and
// the joint model leaves more than kAgreementMseRatio times the log's own
// residual power: the p-value alone rejects tiny differences on 10^5
// samples of residuals that are never exactly white, the ratio says the
// difference matters (at a ratio of 2 half of the log's residual is the
// other logs' model).
struct PhaseAgreement {
  std::size_t samples = 0;
  double mse_own_A2 = 0;    // the log's own fit
  double mse_joint_A2 = 0;  // the joint model on the log
  double lr_statistic = 0;
  int dof = 0;
  double p_value = 1;
  bool agrees = true;
};
struct LogAgreement {
  std::string path;
  bool fitted_alone = false;  // both phases converged on this log alone
  PhaseAgreement short_circuit;
  PhaseAgreement arc;
  bool agrees() const { return !fitted_alone || (short_circuit.agrees && arc.agrees); }
};
constexpr double kAgreementPValue = 1e-3;
constexpr double kAgreementMseRatio = 2.0;

// Whether a converged fit may be used (docs/INTERFACES.md, "When a fit is
// unusable"). It is not when, in either phase:
// - a parameter ran to its bound and is well determined there (relative
//   standard error under options.max_relative_std_error): the data pull it
//   out of the physical range, so no model in the range fits;
// - the current's NRMSE exceeds kUnusableNrmse_pct (the model explains
//   less than 75 % of the current's variance; the paper's own model on its
//   data is at about 25 %) and its residual RMS exceeds kNoiseFloorFactor
//   times the noise floor (the measured current's noise, from its second
//   differences: var(i[n+1] - 2 i[n] + i[n-1]) = 6 sigma^2 for white
//   noise, the median taken against the switches' kinks); a correct model
//   leaves the noise (a factor of 1), a factor of 3 leaves 8/9 of the
//   residual power unexplained;
// - the residuals are a slow error, not noise: r(k) >= kSlowResidual at
//   every lag up to options.max_lag, with the RMS beyond the floor as above;
// or when a log disagrees with the joint model (LogAgreement).
// The diagnosis then names the likely causes, from the data themselves:
// L from the source's own equation E_W = L di/dt + R_L i + u_arc over
// every sample (no model of the load), against the known L (mH typed as H,
// or the time in ms read as s when the phases last seconds); a negative L
// or a negative median of a channel (inverted current or voltage), a mean
// E_W below the mean joint voltage (E_W and u_arc swapped); a known R_L
// far from the logs' own; a phase threshold inside one of the joint
// voltage's two bands.
constexpr double kUnusableNrmse_pct = 50.0;
constexpr double kNoiseFloorFactor = 3.0;
constexpr double kSlowResidual = 0.8;

struct FitVerdict {
  bool usable = true;
  bool accepted = false;  // written anyway (--accept-poor-fit)
  std::vector<std::string> reasons;  // why not usable
  std::vector<std::string> causes;   // the likely causes
  double noise_sd_current_sc_A = 0;  // the noise floor per phase
  double noise_sd_current_arc_A = 0;
  // L and R_L from the source's own equation over every sample; NaN when
  // the logs do not show them.
  double L_from_logs_H = 0;
  double RL_from_logs_ohm = 0;
  // "reasons. Likely cause: ..." for the message of exit 3.
  std::string Text() const;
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
  FitVerdict verdict;                    // set when both phases converged
  std::vector<LogAgreement> agreement;   // per log, when more than one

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

// The verdict on `id` (its agreement already filled when several logs
// were fitted), with the diagnosis when it is unusable. IdentifyModel
// sets it; exposed so that the rule can be applied to any identification.
FitVerdict JudgeIdentification(const std::vector<WeldLog>& logs, const ModelIdentification& id,
                               const IdentificationOptions& options);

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
