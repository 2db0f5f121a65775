# Eight runs of the short glide (tests/campaign/interrupt.sh): the test's
# runner holds the one at 0.7 m until the campaign is interrupted.
format: 1
id: interrupt
seed: 11
scenarios: [../set/short.yaml]
parameters:
  - key: initial.depth
    values: [0.5 m, 0.6 m, 0.7 m, 0.8 m, 0.9 m, 1.0 m, 1.1 m, 1.2 m]
