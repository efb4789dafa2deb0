# Arm (e), not the paper's system: CMA-ES over the weights of a fixed neural controller
# (fgnp_controller.nodes.network: the GNP's observations in, a speed level and a steering
# angle out), on top of config/evolve.yaml: the same episodes, validation, held-out test and
# fitness. The budget matches the GNP's in episodes played: 148 generations x (50 x 3
# training + 10 x 10 validation) = 37,000, against 36,944 to 37,160 for the paper's runs
# (hill climbing included there).
optimizer: cmaes
population: 50               # CMA-ES's lambda (its default for 101 weights would be 17)
generations: 148
hill_climbing:
  top: 0                     # a GNP operator: none here
cmaes:
  sigma: 0.5                 # initial step size; the weights start at 0
