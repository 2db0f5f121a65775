format: 1
id: neg
seed: -1
scenarios: [@SRC@/tests/set/short.yaml]
