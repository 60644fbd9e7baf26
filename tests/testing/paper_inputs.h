// The paper's model and spec as shipped (data/model-paper.json,
// data/spec-paper.json), the inputs most design suites start from.
#pragma once

#include "gmaw/design/control_spec.h"
#include "gmaw/model/circuit_model.h"
#include "testing/data_dir.h"

namespace gmaw::testing {

inline CircuitModel PaperModel() { return ReadCircuitModel(kData + "model-paper.json"); }
inline ControlSpec PaperSpec() { return ReadControlSpec(kData + "spec-paper.json"); }

}  // namespace gmaw::testing
