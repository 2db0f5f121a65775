# A real-time scenario whose limits no loop can meet: no overrun and no
# wake-up later than 1 us.  Its verdict is error "not real time" (exit 8)
# whatever the machine (tests/closed_loop/realtime.sh); the same run with
# --max-overruns 100% --max-latency 3600 on the command line passes.
format: 1
id: strict-latency
title: "Real time with a 1 us latency limit: not real time"
expect: pass
vehicle: ../../../fixtures/vehicles/hug200.yaml
environment:
  density: {value: 998, unit: kg/m^3}
initial:
  depth: {value: 0.5, unit: m}
  ballast: {value: 0, unit: cc}
clock: realtime
realtime:
  max_overruns: 0
  max_latency: {value: 0.001, unit: ms}
duration: {value: 1, unit: s}
seed: 7
controller: {kind: reference, mission: glide, args: "--depth 5 --angle 35"}
checks:
  - {id: afloat, description: "near the surface", kind: max, signal: depth_m, band: [0, 10]}
