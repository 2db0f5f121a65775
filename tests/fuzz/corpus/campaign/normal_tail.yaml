format: 1
id: normal-tail
seed: 3
samples: 3000
scenarios: [@SRC@/tests/set/short.yaml]
parameters:
  - {key: environment.density, dist: normal, mean: 1000, sd: 24.99}
