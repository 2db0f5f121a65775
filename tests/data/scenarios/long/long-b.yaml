# A long lockstep glide (7 days simulated: minutes of wall time), for the
# tests that act on a suite while its scenarios run (tests/cli/processes.sh).
format: 1
id: long-b
title: "Sawtooth glides for 7 days (b)"
requirements: [HUG-REQ-001]
expect: pass
vehicle: ../../../../fixtures/vehicles/hug200.yaml
environment:
  density: {value: 998, unit: kg/m^3}
initial:
  depth: {value: 0.5, unit: m}
  ballast: {value: 0, unit: cc}
clock: lockstep
duration: {value: 168, unit: h}
seed: 3
controller: {kind: reference, mission: glide, args: "--depth 20 --angle 35"}
checks:
  - {id: shallow, kind: max, signal: depth_m, band: [0, 100]}
