# A mission command (MISSION_CMD over CAN) turns the vehicle from 90 to
# 150 deg in the dive; the controller must settle on the new heading.
format: 1
id: heading-change
title: "Heading change 90 -> 150 deg by a mission command in the dive"
requirements: [HUG-REQ-040]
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
seed: 11
controller: {kind: reference, mission: glide, args: "--depth 200 --angle 35 --heading 90"}
timeline:
  - {at: {value: 150, unit: s}, action: mission, command: "--heading 150"}
checks:
  - {id: before, kind: always, signal: yaw_deg, band: [85, 95], window: [100, 150]}
  - {id: turns, description: "within 5 deg of 150 within 60 s of the command", kind: eventually, signal: yaw_deg, band: [145, 155], window: [150, end], within: {value: 60, unit: s}}
  - {id: holds, kind: always, signal: yaw_deg, band: [145, 155], window: [250, 380]}
  - {id: mission-done, kind: at_end, signal: ctrl_state, band: [7, 7]}
