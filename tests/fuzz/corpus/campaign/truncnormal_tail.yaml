format: 1
id: tail
seed: 1
samples: 4
scenarios: [@SRC@/tests/set/short.yaml]
parameters:
  - {key: environment.density, dist: truncnormal, mean: 1000, sd: 1, lo: 1002.9, hi: 1002.9000001}
