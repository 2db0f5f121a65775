# A short lockstep dive for the comparison tests: 240 s of the 35 deg glide,
# long enough for a steady dive (the horizontal speed the drag test moves).
format: 1
id: compare-dive
title: "Short 35 deg dive for the comparison tests"
requirements: [HUG-REQ-010]
tags: [short, compare]
expect: pass
vehicle: ../../fixtures/vehicles/hug200.yaml
environment:
  density: {value: 998, unit: kg/m^3}
  seabed: {value: 1, unit: km}
initial:
  depth: {value: 0.5, unit: m}
  ballast: {value: 0, unit: cc}
clock: lockstep
duration: {value: 240, unit: s}
seed: 5
controller: {kind: reference, mission: glide, args: "--depth 200 --angle 35"}
checks:
  - {id: max-depth, kind: max, signal: depth_m, band: [0, 205]}
  - {id: no-fault, kind: max, signal: ctrl_faults, band: [0, 0]}
