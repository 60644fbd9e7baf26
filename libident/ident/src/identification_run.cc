#include "gmaw/ident/identification_run.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include <openssl/evp.h>

#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/ident/identification_report.h"
#include "gmaw/core/json_file.h"
#include "gmaw/ident/model_file.h"
#include "gmaw/core/number_text.h"

namespace gmaw {
namespace {

// The paper's table Id_results: the model's MSE over its experiment.
constexpr double kPaperMseCurrent_A2 = 436.79;
constexpr double kPaperMseVoltage_V2 = 10.59;

// The digest of a file, hashed in pieces as it is read: file_io's
// Sha256OfFile first copies the whole file through a growing stream
// buffer, ten times the cost of the hash on a 100 kHz log.
std::string FileSha256(const std::string& path) {
  constexpr std::size_t kChunk = 1 << 18;
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) throw InputError(path + ": cannot open: " + std::strerror(errno));
  EVP_MD_CTX* context = EVP_MD_CTX_new();
  bool ok = context != nullptr && EVP_DigestInit_ex(context, EVP_sha256(), nullptr) == 1;
  std::vector<unsigned char> buffer(kChunk);
  while (ok) {
    const std::size_t got = std::fread(buffer.data(), 1, buffer.size(), file);
    if (got > 0) ok = EVP_DigestUpdate(context, buffer.data(), got) == 1;
    if (got < buffer.size()) break;
  }
  ok = ok && std::ferror(file) == 0;
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  ok = ok && EVP_DigestFinal_ex(context, digest, &length) == 1;
  EVP_MD_CTX_free(context);
  std::fclose(file);
  if (!ok) throw InputError(path + ": cannot read");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int k = 0; k < length; ++k) {
    hex.push_back(kHex[digest[k] >> 4]);
    hex.push_back(kHex[digest[k] & 0xF]);
  }
  return hex;
}

std::vector<WeldLog> ReadLogs(const std::vector<std::string>& paths,
                              const LogReadOptions& read) {
  std::vector<WeldLog> logs;
  logs.reserve(paths.size());
  for (const std::string& path : paths) logs.push_back(ReadWeldLog(path, read));
  return logs;
}

void FitLine(std::ostringstream& out, const FitStatistics& fit) {
  out << "  fit: MSE " << FormatDouble("%.4g", fit.mse_current_A2) << " A^2 (current), "
      << FormatDouble("%.4g", fit.mse_voltage_V2) << " V^2 (joint voltage); NRMSE "
      << FormatDouble("%.3g", fit.nrmse_current_pct) << " %; " << fit.segments
      << " segments, " << fit.samples << " samples\n";
}

void SharedLine(std::ostringstream& out, const char* phase, const SharedParametersTest& t) {
  out << "shared " << phase << " parameters: LR " << FormatDouble("%.4g", t.lr_statistic)
      << " (dof " << t.dof << "), p = " << FormatDouble("%.3g", t.p_value) << ", AIC shared "
      << FormatDouble("%.8g", t.aic_shared) << ", separate " << FormatDouble("%.8g", t.aic_separate)
      << ": " << (t.shared ? "shared" : "NOT shared") << "\n";
}

void OperatingPointsText(std::ostringstream& out, const OperatingPointsIdentification& op) {
  const ModelFamily& family = op.family;
  for (const OperatingPointIdentification& point : op.points) {
    out << "operating point " << FormatSetPoint({op.variable, point.set_point}) << " (";
    for (std::size_t k = 0; k < point.log_paths.size(); ++k) {
      out << (k > 0 ? ", " : "") << point.log_paths[k];
    }
    out << "):";
    for (const PhaseIdentification* phase :
         {&point.identification.short_circuit, &point.identification.arc}) {
      for (const ParameterEstimate& e : phase->parameters) {
        out << " " << e.name << " " << FormatDouble("%.6g", e.value) << " +/- "
            << FormatDouble("%.3g", e.std_error);
      }
    }
    out << (point.identification.verdict.usable ? "" : " (NOT USABLE)") << "\n";
  }
  SharedLine(out, "short-circuit", family.short_circuit_shared);
  SharedLine(out, "arc", family.arc_shared);
  out << "family over [" << FormatSetPoint({op.variable, family.min_set_point()}) << ", "
      << FormatSetPoint({op.variable, family.max_set_point()}) << "]:";
  for (int index = 0; index < kFamilyParameterCount; ++index) {
    out << (index > 0 ? "," : "") << " " << FamilyParameterName(index) << " degree "
        << family.parameters[index].degree;
  }
  out << "; the top-level model is the family at its centre, "
      << FormatSetPoint({op.variable, family.centre()}) << "\n";
}

}  // namespace

SourceParameters ParseKnownValues(std::string_view text) {
  SourceParameters known;
  bool have_L = false, have_RL = false;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item(text.substr(start, comma - start));
    start = comma + 1;
    if (item.empty()) continue;
    const std::size_t equals = item.find('=');
    if (equals == std::string::npos) {
      throw InputError("--known: '" + item + "' is not KEY=VALUE (L_H=1.8e-4,RL_ohm=0.016)");
    }
    const std::string key = item.substr(0, equals);
    const std::string value_text = item.substr(equals + 1);
    double value = 0;
    std::size_t used = 0;
    try {
      value = std::stod(value_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != value_text.size()) {
      throw InputError("--known: " + key + " = '" + value_text + "' is not a number");
    }
    if (!(std::isfinite(value) && value > 0)) {
      throw InputError("--known: " + key + " = " + value_text +
                       " must be finite and positive (it is a physical inductance or "
                       "resistance of the source)");
    }
    bool* seen = key == "L_H" ? &have_L : key == "RL_ohm" ? &have_RL : nullptr;
    if (seen == nullptr) {
      throw InputError("--known: unknown key '" + key + "' (expected L_H and RL_ohm)");
    }
    // The box a model file may hold (circuit_model.h): outside it the
    // plant's matrix exponential and every fit are meaningless.
    const CircuitModelRanges& ranges = kCircuitModelRanges;
    const double lo = key == "L_H" ? ranges.L_min_H : ranges.resistance_min_ohm;
    const double hi = key == "L_H" ? ranges.L_max_H : ranges.resistance_max_ohm;
    if (value < lo || value > hi) {
      throw InputError("--known: " + key + " = " + value_text + " is outside the accepted range [" +
                       FormatDouble("%g", lo) + ", " + FormatDouble("%g", hi) + "] " +
                       (key == "L_H" ? "H" : "ohm") + " of a welding source and its cable");
    }
    if (*seen) throw InputError("--known: " + key + " is given twice");
    *seen = true;
    (key == "L_H" ? known.L_H : known.RL_ohm) = value;
  }
  if (!have_L || !have_RL) {
    throw InputError(std::string("--known: ") + (have_L ? "RL_ohm" : "L_H") +
                     " is missing (the source's L_H and RL_ohm are known a priori: "
                     "--known L_H=1.8e-4,RL_ohm=0.016)");
  }
  return known;
}

IdentificationResult RunIdentification(const IdentificationRequest& request) {
  // The outputs are checked before any work: none may be one of the logs.
  std::vector<std::string> inputs = request.log_paths;
  inputs.insert(inputs.end(), request.validate_paths.begin(), request.validate_paths.end());
  OutputFiles outputs(inputs);
  outputs.Declare(request.model_path);
  if (!request.report_path.empty()) outputs.Declare(request.report_path);
  CircuitModel check;
  check.known = request.known;
  try {
    ValidateCircuitModel(check);
  } catch (const std::invalid_argument& error) {
    throw InputError(std::string("known values: ") + error.what());
  }
  LogReadOptions read = request.read;
  read.require_source_voltage = true;
  read.require_current = true;
  read.require_joint_voltage = true;
  const std::vector<WeldLog> logs = ReadLogs(request.log_paths, read);
  const SetPointFlags flags = ParseSetPointFlags(request.set_points);
  const std::vector<std::optional<SetPoint>> set_points =
      ResolveLogSetPoints(logs, flags, request.validate_paths);

  IdentificationResult result;
  std::vector<WeldLog> validation_logs;     // with a family: read before the fits
  std::vector<double> validation_set_points;
  std::vector<SetPoint> known_set_points;
  for (const std::optional<SetPoint>& set_point : set_points) {
    if (set_point) known_set_points.push_back(*set_point);
  }
  const bool several = std::any_of(
      known_set_points.begin(), known_set_points.end(),
      [&](const SetPoint& s) { return s.value != known_set_points.front().value; });
  if (!several) {
    if (!known_set_points.empty()) result.set_point = known_set_points.front();
    result.identification = IdentifyModel(logs, request.known, request.options);
    if (!result.identification.IsUsable()) {
      throw UnusableResult(result.identification.UnusableReason());
    }
  } else {
    // A validation log of a family is scored at its own set-point, which
    // must lie in the logged range: checked before any fit.
    const auto [lowest, highest] = std::minmax_element(
        known_set_points.begin(), known_set_points.end(),
        [](const SetPoint& a, const SetPoint& b) { return a.value < b.value; });
    const SetPointVariable variable = lowest->variable;
    const std::string range = "[" + FormatSetPoint(*lowest) + ", " + FormatSetPoint(*highest) + "]";
    for (const std::string& path : request.validate_paths) {
      validation_logs.push_back(ReadWeldLog(path, read));
      const std::optional<SetPoint> at = ResolveOneSetPoint(validation_logs.back(), flags);
      if (!at) {
        throw InputError(path + ": a validation log of logs at several set-points needs its "
                         "own (a `# set_point:` line or --set-point \"" + path + "=...\")");
      }
      if (at->variable != variable || at->value < lowest->value || at->value > highest->value) {
        throw InputError(path + ": set-point " + FormatSetPoint(*at) +
                         " is outside the logs' range " + range +
                         " (the family is not extrapolated)");
      }
      validation_set_points.push_back(at->value);
    }
    result.operating_points =
        IdentifyOperatingPoints(logs, known_set_points, request.known, request.options);
    if (!result.operating_points->IsUsable()) {
      throw UnusableResult(result.operating_points->UnusableReason());
    }
    result.identification = TopLevelIdentification(*result.operating_points);
  }
  FitVerdict& verdict = result.identification.verdict;
  if (!verdict.usable) {
    if (!request.accept_poor_fit) {
      throw UnusableResult("the fit must not be used: " + verdict.Text() +
                           " (no model written; --accept-poor-fit writes it with this verdict)");
    }
    verdict.accepted = true;
  }
  if (!result.operating_points) {
    for (const std::string& path : request.validate_paths) {
      const WeldLog log = ReadWeldLog(path, read);
      result.validations.push_back(
          ValidateModel(result.identification.model, log, request.options));
    }
  } else {
    const ModelFamily& family = result.operating_points->family;
    for (std::size_t k = 0; k < validation_logs.size(); ++k) {
      result.validation_set_points.push_back(validation_set_points[k]);
      result.validations.push_back(ValidateModel(family.At(validation_set_points[k]),
                                                 validation_logs[k], request.options));
    }
  }

  // Everything is made before anything is written.
  std::vector<std::string> sha256, validation_sha256;
  for (const std::string& path : request.log_paths) sha256.push_back(FileSha256(path));
  for (const std::string& path : request.validate_paths) {
    validation_sha256.push_back(FileSha256(path));
  }
  const std::string model_text =
      DumpJson(ModelFileJson(result.identification, request.options, sha256,
                             result.validations, validation_sha256,
                             {result.set_point, result.operating_points
                                                    ? &*result.operating_points
                                                    : nullptr}));
  std::string report_text;
  if (!request.report_path.empty()) {
    report_text = IdentificationReport(result, logs, request.options).Render();
  }
  outputs.Stage(request.model_path, model_text);
  if (!request.report_path.empty()) outputs.Stage(request.report_path, report_text);
  outputs.Commit();
  return result;
}

std::string IdentificationSummaryText(const IdentificationResult& result) {
  const ModelIdentification& id = result.identification;
  std::ostringstream out;
  for (const IdentificationSource& source : id.sources) {
    out << source.path << ": " << source.samples << " samples at "
        << FormatDouble("%.6g", source.rate_Hz / 1e3) << " kHz, " << source.short_circuits
        << " short circuits, " << source.arcs << " arcs\n";
  }
  for (const PhaseIdentification* phase : {&id.short_circuit, &id.arc}) {
    const IdentificationExclusions& ex = phase->exclusions;
    out << PhaseName(phase->phase) << " (" << phase->summary.iterations
        << " iterations; left out: " << ex.samples_after_switch << " samples after and "
        << ex.samples_before_switch << " before the switches, "
        << ex.samples_current_full_scale + ex.samples_voltage_full_scale
        << " at ADC full scale, " << ex.segments_with_gap + ex.segments_too_short
        << " segments)\n";
    for (const ParameterEstimate& e : phase->parameters) {
      char line[200];
      std::snprintf(line, sizeof line,
                    "  %-10s %-12.6g +/- %-10.3g (%5.2g %%)  95 %%: [%.6g, %.6g]\n",
                    e.name.c_str(), e.value, e.std_error, 100.0 * e.relative_std_error,
                    e.ci95_low, e.ci95_high);
      out << line;
    }
    FitLine(out, phase->fit);
    const ResidualCorrelation& rc = phase->residuals;
    out << "  residuals: " << (rc.white ? "white" : "NOT white") << " ("
        << rc.autocorrelation_outside << " of " << rc.autocorrelation.size()
        << " lags outside the 99 % band)";
    if (rc.input_constant) {
      out << "; E_W constant, no cross-correlation\n";
    } else {
      out << "; " << rc.input_cross_correlation_outside << " of "
          << rc.input_cross_correlation.size() << " lags correlated with E_W\n";
    }
    for (const std::string& warning : phase->warnings) out << "  warning: " << warning << "\n";
  }
  for (const LogAgreement& a : id.agreement) {
    out << "agreement of " << a.path << " with the joint model: ";
    if (!a.fitted_alone) {
      out << "not tested (it does not fit alone)\n";
      continue;
    }
    for (const PhaseAgreement* p : {&a.short_circuit, &a.arc}) {
      out << (p == &a.short_circuit ? "short circuit" : "; arc") << " MSE "
          << FormatDouble("%.4g", p->mse_joint_A2) << " A^2 (alone "
          << FormatDouble("%.4g", p->mse_own_A2) << "), LR " << FormatDouble("%.3g", p->lr_statistic)
          << ", p = " << FormatDouble("%.2g", p->p_value);
    }
    out << (a.agrees() ? ": agrees\n" : ": DISAGREES\n");
  }
  if (result.set_point) out << "set-point: " << FormatSetPoint(*result.set_point) << "\n";
  if (result.operating_points) OperatingPointsText(out, *result.operating_points);
  if (!id.verdict.usable) out << "verdict: NOT USABLE (accepted): " << id.verdict.Text() << "\n";
  out << "both phases: MSE " << FormatDouble("%.4g", id.mse_current_A2) << " A^2 and "
      << FormatDouble("%.4g", id.mse_voltage_V2) << " V^2 (the paper's model on its data: "
      << kPaperMseCurrent_A2 << " A^2 and " << kPaperMseVoltage_V2 << " V^2)\n";
  for (const ModelValidation& v : result.validations) {
    out << "validation on " << v.source.path << ": MSE "
        << FormatDouble("%.4g", v.mse_current_A2) << " A^2 and "
        << FormatDouble("%.4g", v.mse_voltage_V2) << " V^2 (short circuit NRMSE "
        << FormatDouble("%.3g", v.short_circuit.nrmse_current_pct) << " %, arc "
        << FormatDouble("%.3g", v.arc.nrmse_current_pct) << " %)\n";
  }
  return out.str();
}

}  // namespace gmaw
