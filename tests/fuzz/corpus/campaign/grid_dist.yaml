format: 1
id: grid-dist
seed: 7
samples: 2
scenarios: [@SRC@/tests/set/short.yaml]
parameters:
  - {key: environment.density, values: [998, "999 kg/m^3", "*1.001"]}
  - {key: title, values: [a, "b c"]}
  - {key: initial.depth, dist: uniform, lo: 0.1 m, hi: 1 m}
  - {key: vehicle.hull_hydrodynamics.cd_axial, dist: normal, mean: "*1", sd: "*0.05"}
