# The controller hangs at 30 s and the bench is not told (controller_hang):
# in lockstep the bench waits for the answer of the cycle, then ends the
# run as an error (exit 7) with a complete record that says why
# (tests/closed_loop/lockstep.sh).
format: 1
id: controller-hang
title: "Controller hangs at 30 s: the lockstep run ends, exit 7"
requirements: [HUG-REQ-042]
expect: pass
vehicle: ../../../fixtures/vehicles/hug200.yaml
environment:
  density: {value: 998, unit: kg/m^3}
  seabed: {value: 1, unit: km}
initial:
  depth: {value: 0.5, unit: m}
  ballast: {value: 0, unit: cc}
clock: lockstep
duration: {value: 120, unit: s}
seed: 42
controller: {kind: reference, mission: glide, args: "--depth 200 --angle 35"}
timeline:
  - {at: {value: 30, unit: s}, action: fault_on, fault: controller_hang}
checks:
  - {id: dives, description: "diving before the hang", kind: max, signal: depth_m, band: [2, 50], window: [0, 29]}
  - {id: at-end, description: "never reached: the run ends at the hang", kind: at_end, signal: ctrl_state, band: [1, 1]}
