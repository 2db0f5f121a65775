format: 1
id: hex
seed: 1
samples: 0x10
scenarios: [@SRC@/tests/set/short.yaml]
