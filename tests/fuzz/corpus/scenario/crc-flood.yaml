# 1000 frames/s with corrupt CRCs and false values on the DEPTH and
# IMU_ATTITUDE identifiers for 5 minutes: the controller must reject every
# one and fly on.
format: 1
id: crc-flood
title: "CRC corruption flood, 1000 frames/s for 300 s: all rejected, glide unaffected"
requirements: [HUG-REQ-071]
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
seed: 21
controller: {kind: reference, mission: glide, args: "--depth 200 --angle 35"}
timeline:
  - {at: {value: 100, unit: s}, action: fault_on, fault: crc_corruption, params: {rate: 1000}}
  - {at: {value: 400, unit: s}, action: fault_off, fault: crc_corruption}
checks:
  - {id: steady-dive-angle, kind: always, signal: path_angle_deg, band: [-37, -33], window: [150, 300]}
  - {id: flags-bad-frames, description: "the controller flags bad frames (bit 4) and nothing else", kind: max, signal: ctrl_faults, band: [16, 16]}
  - {id: max-depth, kind: max, signal: depth_m, band: [0, 205]}
  - {id: mission-done, kind: at_end, signal: ctrl_state, band: [7, 7]}
