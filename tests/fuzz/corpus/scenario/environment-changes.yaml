# The water changes under the vehicle: a current step, denser water below
# 100 m (a halocline), and the seabed rising to 160 m under the track; the
# controller turns on altitude instead of depth.
format: 1
id: environment-changes
title: "Current step, density change and a rising seabed"
requirements: [HUG-REQ-051]
expect: pass
vehicle: @SRC@/fixtures/vehicles/hug200.yaml
environment:
  density: {value: 998, unit: kg/m^3}   # fresh water (a lake): the vehicle is trimmed for it
  seabed: {value: 1, unit: km}
initial:
  depth: {value: 0.5, unit: m}
  ballast: {value: 0, unit: cc}
clock: lockstep
duration: {value: 25, unit: min}
seed: 24
controller: {kind: reference, mission: glide, args: "--depth 200 --angle 35"}
timeline:
  - {at: {value: 60, unit: s}, action: fault_on, fault: current_step, params: {north: 0, east: 0.2}}
  - {when: "depth_m > 100", action: fault_on, fault: density_change, params: {density: 999}}
  - {at: {value: 150, unit: s}, action: fault_on, fault: seabed_rise, params: {depth: 160}}
checks:
  - {id: altitude-turn, description: "turns on altitude above the risen seabed", kind: max, signal: depth_m, band: [130, 157]}
  - {id: clear-of-bottom, kind: min, signal: altitude_m, band: [3, 1000]}
  - {id: mission-done, kind: at_end, signal: ctrl_state, band: [7, 7]}
