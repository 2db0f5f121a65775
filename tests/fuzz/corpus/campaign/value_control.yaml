format: 1
id: empty
seed: 1
scenarios: [@SRC@/tests/set/short.yaml]
parameters:
  - {key: title, values: [a, "", "\e]0;x\a"]}
