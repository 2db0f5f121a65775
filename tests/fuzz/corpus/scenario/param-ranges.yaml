# One 35-degree dive-and-climb cycle to 200 m of the reference controller,
# with a leak alarm in the climb.  See README.md in this folder.
format: 1
id: nominal-glide-35
title: "Nominal 35 deg glide cycle to 200 m, leak alarm on the way up"
requirements: [HUG-REQ-010, HUG-REQ-021, HUG-REQ-042]
expect: pass
vehicle: @SRC@/fixtures/vehicles/hug200.yaml
environment:
  density: {value: 1025, unit: kg/m^3}
  seabed: {value: 1, unit: km}
  current:
    - {depth: {value: 0, unit: m}, north: {value: 0.2, unit: kn}, east: {value: 0, unit: m/s}}
    - {depth: {value: 100, unit: m}, north: {value: 0.05, unit: m/s}, east: {value: 0.02, unit: m/s}}
initial:
  depth: {value: 0.5, unit: m}
  ballast: {value: 0, unit: cc}
clock: lockstep
duration: {value: 40, unit: min}
seed: 42
controller:
  kind: reference
  mission: glide
  args: "--depth 200 --angle 35 --cycles 1"
timeline:
  - {when: "depth_m > 150", action: set, params: {current_scale: 1.5}}
  - {at: {value: 1500, unit: s}, action: set, params: {current_north: 1e308, hb_timeout: -5}}
  - {at: {value: 1600, unit: s}, action: set, params: {density: 1e308, seabed: 0}}
  - {at: {value: 1700, unit: s}, action: fault_on, fault: crc_corruption, params: {rate: 0}}
checks:
  - id: max-depth
    description: "depth never beyond 205 m"
    kind: max
    signal: depth_m
    band: [0, 205]
    unit: m
  - id: steady-dive-angle
    description: "path angle within 35 +/- 2 deg in the steady dive"
    kind: always
    signal: path_angle_deg
    band: [-37, -33]
    unit: deg
    window: [200, 500]
  - id: reaches-depth
    kind: eventually
    signal: depth_m
    band: [190, 210]
    within: {value: 15, unit: min}
  - id: leak-to-surfacing
    description: "leak alarm -> controller commands surfacing within 5 s"
    kind: time_between
    from_event: leak
    to_event: "cmd_ballast_cc > 449"
    limit: {value: 5, unit: s}
  - id: ends-at-surface
    kind: at_end
    signal: depth_m
    band: [0, 2]
    window: [0, end]
