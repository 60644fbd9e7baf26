# gmaw::model: the switched equivalent circuit (short circuit: R1, R2, C;
# arc: R_arc, E_ac; the source's L and R_L) and its exact discrete plant.
gmaw_part(model DEPENDS core PUBLIC_LIBS Eigen3::Eigen)
