# One nominal 35-degree dive-and-climb cycle to 200 m (paper, Table 2), the
# reference controller in lockstep.  The current strengthens by half once
# the vehicle is below 150 m (a condition-triggered timeline event).
format: 1
id: nominal-glide-35
title: "Nominal 35 deg glide cycle to 200 m"
requirements: [HUG-REQ-010, HUG-REQ-011, HUG-REQ-021]
expect: pass
vehicle: @SRC@/fixtures/vehicles/hug200.yaml
environment:
  density: {value: 998, unit: kg/m^3}   # fresh water (a lake): the vehicle is trimmed for it
  seabed: {value: 1, unit: km}
  current:
    - {depth: {value: 0, unit: m}, north: {value: 0.2, unit: kn}, east: {value: 0, unit: m/s}}
    - {depth: {value: 100, unit: m}, north: {value: 0.05, unit: m/s}, east: {value: 0.02, unit: m/s}}
initial:
  depth: {value: 0.5, unit: m}
  ballast: {value: 0, unit: cc}
clock: lockstep
duration: {value: 25, unit: min}
seed: 42
controller:
  kind: reference
  mission: glide
  args: "--depth 200 --angle 35 --cycles 1"
timeline:
  - {when: "depth_m > 150", action: set, params: {current_scale: 1.5}}
checks:
  - {id: max-depth, description: "depth never beyond 205 m", kind: max, signal: depth_m, band: [0, 205], unit: m}
  - {id: reaches-depth, description: "reaches the 200 m turn", kind: eventually, signal: depth_m, band: [190, 210], within: {value: 10, unit: min}}
  - {id: steady-dive-angle, description: "path angle within 35 +/- 2 deg in the steady dive", kind: always, signal: path_angle_deg, band: [-37, -33], window: [150, 300]}
  - {id: heading-held, description: "heading within 90 +/- 5 deg in the steady dive", kind: always, signal: yaw_deg, band: [85, 95], window: [150, 300]}
  - {id: no-watchdog, description: "the controller's heartbeat never lost", kind: max, signal: watchdog, band: [0, 0]}
  - {id: no-fault, description: "the controller reports no fault", kind: max, signal: ctrl_faults, band: [0, 0]}
  - {id: ends-at-surface, kind: at_end, signal: depth_m, band: [0, 2]}
  - {id: mission-done, description: "the controller reports its mission done", kind: at_end, signal: ctrl_state, band: [7, 7]}
