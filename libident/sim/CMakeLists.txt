# gmaw::sim: the process simulator (the switched circuit driven by E_W),
# metal transfer, excitation signals and the acquisition chain.
gmaw_part(sim DEPENDS core model log controller)
