# 48 short lockstep runs: 2 grid points x 24 draws of three dispersions.
format: 1
id: local
seed: 2027
samples: 3

scenarios: [@SRC@/tests/set/short.yaml]
parameters:
  - key: environment.density
    values: [998, "999 kg/m^3"]
  - key: vehicle.hull_hydrodynamics.cd_axial
    dist: uniform
    lo: "*0.8"
    hi: "*1.2"
  - key: initial.depth
    dist: truncnormal
    mean: 0.5 m
    sd: 0.2 m
    lo: 0.1 m
    hi: 1 m
  - key: environment.current[0].north
    dist: normal
    mean: 0.1
    sd: 0.02
