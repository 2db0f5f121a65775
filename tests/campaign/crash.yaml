# Three runs of the short glide; the test's runner makes the one at 0.7 m
# die by SIGSEGV (as a controller in the bench's process would take it down).
format: 1
id: crash
seed: 5
scenarios: [../set/short.yaml]
parameters:
  - key: initial.depth
    values: [0.5 m, 0.6 m, 0.7 m]
