format: 1
id: same
seed: 1
scenarios: [@SRC@/tests/set/short.yaml]
parameters:
  - {key: 'checks[max-depth].band[1]', values: [205]}
  - {key: 'checks[0].band[1]', values: [206]}
  - {key: environment.density, values: [998]}
  - {key: environment.density.value, values: [999]}
