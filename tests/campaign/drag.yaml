# Sensitivity: 20 draws of the axial drag coefficient, +-20 % (uniform).
format: 1
id: drag
seed: 11
samples: 20
scenarios: [glide.yaml]
parameters:
  - key: vehicle.hull_hydrodynamics.cd_axial
    dist: uniform
    lo: "*0.8"
    hi: "*1.2"
