# A scenario whose title carries terminal control sequences and a line
# break: the summary (summary.txt, the console) must show them escaped.
format: 1
id: hostile-title
title: "Hostile\e[2J\e[H title\r\nOK       forged-line\u009b31m end"
requirements: [HUG-REQ-060]
expect: pass
vehicle: ../../../fixtures/vehicles/hug200.yaml
environment:
  density: {value: 998, unit: kg/m^3}
initial:
  depth: {value: 0.5, unit: m}
  ballast: {value: 0, unit: cc}
clock: lockstep
duration: {value: 20, unit: s}
seed: 14
controller: {kind: reference, mission: glide, args: "--depth 20 --angle 35"}
checks:
  - {id: shallow, kind: max, signal: depth_m, band: [0, 100]}
