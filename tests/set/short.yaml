# A short lockstep glide for the --set tests: 60 s of dive, a leak at 30 s.
format: 1
id: set-short
title: "Short glide for the --set tests"
requirements: [HUG-REQ-010, HUG-REQ-060]
tags: [short, set]
expect: pass
vehicle: ../../fixtures/vehicles/hug200.yaml
environment:
  density: {value: 998, unit: kg/m^3}
  seabed: {value: 1, unit: km}
  current:
    - {depth: {value: 0, unit: m}, north: {value: 0.1, unit: m/s}, east: {value: 0, unit: m/s}}
initial:
  depth: {value: 0.5, unit: m}
  ballast: {value: 0, unit: cc}
clock: lockstep
duration: {value: 60, unit: s}
seed: 7
controller: {kind: reference, mission: glide, args: "--depth 200 --angle 35"}
timeline:
  - {at: {value: 30, unit: s}, action: fault_on, fault: imu_gyro_bias, params: {bias_deg_s: 0.5}}
checks:
  - {id: max-depth, kind: max, signal: depth_m, band: [0, 205]}
  - {id: heading, kind: at_end, signal: yaw_deg, band: [0, 360]}
