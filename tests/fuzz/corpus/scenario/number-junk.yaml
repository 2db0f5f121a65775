# Numbers with trailing text: each is refused, not read as its prefix.
format: 1
id: number-junk
title: "numbers with trailing text"
expect: pass
vehicle: @SRC@/fixtures/vehicles/hug200.yaml
environment:
  density: {value: 0.30abc, unit: kg/m^3}
initial: {depth: {value: 2_0, unit: m}, ballast: {value: 1e1x, unit: cc}}
clock: lockstep
duration: {value: 15min, unit: s}
seed: 1.5
controller: {kind: reference, mission: glide}
checks:
  - {id: c, kind: at_end, signal: depth_m, band: [0, 10abc]}
