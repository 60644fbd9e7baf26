#pragma once
// The verdict on a converged fit and the logs' agreement with the joint
// model (the rules are in gmaw/ident/model_identification.h).

#include <functional>
#include <vector>

#include "gmaw/ident/identification_options.h"
#include "gmaw/ident/model_identification.h"
#include "gmaw/log/weld_log.h"

namespace gmaw::ident_internal {

using IdentifyFunction = std::function<ModelIdentification(const WeldLog&)>;

// Each log fitted alone (by `identify`) and scored with the joint model.
std::vector<LogAgreement> CompareLogs(const std::vector<WeldLog>& logs,
                                      const ModelIdentification& joint,
                                      const IdentificationOptions& options,
                                      const IdentifyFunction& identify);

// The verdict, with the diagnosis when the fit is unusable; reads
// id.agreement.
FitVerdict JudgeFit(const std::vector<WeldLog>& logs, const ModelIdentification& id,
                    const IdentificationOptions& options);

}  // namespace gmaw::ident_internal
