format: 1
id: combination
seed: 1
scenarios: [@SRC@/tests/set/short.yaml]
parameters:
  - {key: duration, values: [40 s]}
  - {key: 'timeline[0].at', values: [50 s]}
