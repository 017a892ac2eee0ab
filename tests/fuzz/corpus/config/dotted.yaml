trial.seed: 7
sim.substeps: 4
