#pragma once
// The plant of each phase as a transfer function from E_W to the weld
// current i, in continuous time (the paper's equations) and sampled by the
// zero-order hold of the power stage at the control rate.
//
// Short circuit, eq. (29):
//   I_sc(s)/E_W(s) = (C R_2 s + 1) /
//                    (C L R_2 s^2 + (L + C R_L R_2 + C R_1 R_2) s + R_1 + R_2 + R_L)
// Electric arc, eq. (32), E_ac entering as a constant disturbance:
//   I_ea(s)/(E_W(s) - E_ac) = 1 / (L s + R_L + R_arc)
//
// Sampled: E_W held constant over each period T, the exact discretisation
// of switched_plant.h (Phi, Gamma = exp([A B; 0 0] T)) read as
//   P(z) = c (z I - Phi)^-1 Gamma_E,    c = [1 0]  (the current)
// which in the short circuit is
//   P(z) = (g_0 z + Phi_01 g_1 - Phi_11 g_0) / (z^2 - tr(Phi) z + det(Phi))
// and in the arc, where v_c plays no part,
//   P(z) = g_0 / (z - Phi_00),
// with g = Gamma_E the column of Gamma that multiplies E_W.

#include "gmaw/design/transfer_function.h"
#include "gmaw/model/circuit_model.h"

namespace gmaw {

// Eq. (29) or (32). Throws std::invalid_argument on a model that
// ValidateCircuitModel refuses.
TransferFunction PlantTransferFunction(const CircuitModel& model, Phase phase);

// The zero-order-hold sampling of the same plant at `sample_time_s` (> 0).
TransferFunction SampledPlantTransferFunction(const CircuitModel& model,
                                              Phase phase,
                                              double sample_time_s);

}  // namespace gmaw
