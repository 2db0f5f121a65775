# A 300 s lockstep dive (no fault) for the campaign tests.
format: 1
id: camp-glide
title: "A 300 s dive for the campaign tests"
requirements: [HUG-REQ-010, HUG-REQ-060]
tags: [short, campaign]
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
duration: {value: 300, unit: s}
seed: 7
controller: {kind: reference, mission: glide, args: "--depth 200 --angle 35"}
checks:
  - {id: max-depth, kind: max, signal: depth_m, band: [0, 205]}
  - {id: heading, kind: at_end, signal: yaw_deg, band: [0, 360]}
