# Determinism under load (tests/closed_loop/load.sh): a short glide in
# lockstep whose controller is killed and started afresh, so that the run
# meets it with the start handshake twice (the start, after the restart).
# No controller_silent: over an interface the bench silences hugctl with
# SIGSTOP, which the test's own random stops would undo.  The same seed twice, once on a
# quiet machine and once with every core busy and the controller stopped
# at random: the record must be the same, byte for byte.
format: 1
id: restarts
title: "A glide to 30 m with a restart (determinism under load)"
expect: pass
vehicle: ../../../fixtures/vehicles/hug200.yaml
environment:
  density: {value: 998, unit: kg/m^3}
  seabed: {value: 1, unit: km}
initial:
  depth: {value: 0.5, unit: m}
  ballast: {value: 0, unit: cc}
clock: lockstep
duration: {value: 5, unit: min}
seed: 77
controller: {kind: reference, mission: glide, args: "--depth 30 --angle 30"}
timeline:
  - {at: {value: 120, unit: s}, action: fault_on, fault: controller_crash, params: {duration: 5}}
checks:
  - {id: trips, description: "the watchdog sees the controller gone", kind: time_between, from_event: fault_on, to_event: watchdog_trip, limit: {value: 1.5, unit: s}}
  - {id: dives, kind: max, signal: depth_m, band: [20, 45]}
  - {id: back, description: "the controller's heartbeat again after the restart", kind: time_between, from_event: fault_off, to_event: watchdog_clear, limit: {value: 1, unit: s}}
