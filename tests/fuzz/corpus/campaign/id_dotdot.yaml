format: 1
id: ..
seed: 1
scenarios: [@SRC@/tests/set/short.yaml]
