#pragma once
// gmaw-ident's report (--report R.html): why the identified model can be
// trusted, or where it cannot.
//
// - the logs used, and what was left out of the fit and why;
// - per phase, the parameter table with standard errors and 95 % intervals,
//   the correlation matrix, the fit statistics and the warnings;
// - measured against simulated current and joint voltage over the whole
//   first log, and zoomed on a few cycles (the paper's figure "Switched
//   model vs experimental data");
// - the current's residuals over those cycles, and per phase their
//   autocorrelation with its 99 % band;
// - the validation logs' scores.

#include <vector>

#include "gmaw/report/html_report.h"
#include "gmaw/ident/identification_options.h"
#include "gmaw/ident/identification_run.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {

// `logs` are the logs the result was identified from, in the same order.
// Renders the figures with gnuplot: throws std::runtime_error if gnuplot
// fails.
HtmlReport IdentificationReport(const IdentificationResult& result,
                                const std::vector<WeldLog>& logs,
                                const IdentificationOptions& options);

}  // namespace gmaw
