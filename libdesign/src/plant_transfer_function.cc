#include "gmaw/design/plant_transfer_function.h"

#include "gmaw/model/switched_plant.h"

namespace gmaw {

TransferFunction PlantTransferFunction(const CircuitModel& model, Phase phase) {
  ValidateCircuitModel(model);
  const double L = model.known.L_H;
  const double RL = model.known.RL_ohm;
  if (phase == Phase::kShortCircuit) {
    const double R1 = model.short_circuit.R1_ohm;
    const double R2 = model.short_circuit.R2_ohm;
    const double C = model.short_circuit.C_F;
    return {Polynomial({C * R2, 1.0}),
            Polynomial({C * L * R2, L + C * RL * R2 + C * R1 * R2, R1 + R2 + RL}),
            0.0};
  }
  return {Polynomial::Constant(1.0),
          Polynomial({L, RL + model.arc.R_arc_ohm}), 0.0};
}

TransferFunction SampledPlantTransferFunction(const CircuitModel& model,
                                              Phase phase,
                                              double sample_time_s) {
  ValidateCircuitModel(model);
  const DiscretePhase d = DiscretisePhase(model, phase, sample_time_s);
  const Eigen::Vector2d g = d.Gamma.col(0);
  if (phase == Phase::kShortCircuit) {
    return {Polynomial({g(0), d.Phi(0, 1) * g(1) - d.Phi(1, 1) * g(0)}),
            Polynomial({1.0, -d.Phi.trace(),
                        d.Phi(0, 0) * d.Phi(1, 1) - d.Phi(0, 1) * d.Phi(1, 0)}),
            sample_time_s};
  }
  return {Polynomial::Constant(g(0)), Polynomial({1.0, -d.Phi(0, 0)}),
          sample_time_s};
}

}  // namespace gmaw
