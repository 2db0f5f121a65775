# The board under test on the bench power supply (fixtures/instruments):
# a brown-out it rides through, a brown-out below its minimum voltage that
# resets it, a power cycle, and a change of the supply voltage.  The
# reference controller stands in for the board: unpowered, it sends
# nothing (the bench's watchdog trips); powered again, it boots afresh.
# Needs a supply: `hugbench test --psu FILE` names the station's (the
# tests start hugpsu and give its port).
format: 1
id: power-cycle-brownout
title: "Board supply: brown-outs, a power cycle and a voltage change"
requirements: [HUG-REQ-090, HUG-REQ-091]
expect: pass
vehicle: @SRC@/fixtures/vehicles/hug200.yaml
environment:
  density: {value: 998, unit: kg/m^3}   # fresh water (a lake): the vehicle is trimmed for it
  seabed: {value: 1, unit: km}
initial:
  depth: {value: 0.5, unit: m}
  ballast: {value: 0, unit: cc}
clock: lockstep
duration: {value: 400, unit: s}
seed: 90
controller: {kind: reference, mission: glide, args: "--depth 50 --angle 35"}
instruments:
  power_supply:
    description: @SRC@/fixtures/instruments/psu-sim.yaml
    voltage: {value: 24, unit: V}
    current_limit: {value: 3, unit: A}
    board_min_voltage: {value: 18, unit: V}   # the board's brown-out reset threshold
    read_period: {value: 100, unit: ms}
timeline:
  - {at: {value: 60, unit: s}, action: brownout, params: {volts: 20, duration: 5}}
  - {at: {value: 100, unit: s}, action: brownout, params: {volts: 12, duration: 2}}
  - {at: {value: 200, unit: s}, action: power_off, params: {duration: 10}}
  - {at: {value: 300, unit: s}, action: set_voltage, params: {volts: 28}}
checks:
  - {id: start-24v, description: "24 V on the board from the start", kind: at_end, signal: psu_output, band: [1, 1]}
  - {id: ride-through-dip, description: "the 20 V dip reaches the board", kind: min, signal: psu_v, band: [19.9, 20.1], window: [60, 66]}
  - {id: ride-through, description: "above 18 V the board keeps running", kind: always, signal: watchdog, band: [0, 0], window: [55, 99]}
  - {id: brownout-reset, description: "at 12 V the board loses its power", kind: min, signal: board_power, band: [0, 0], window: [100, 103]}
  - {id: brownout-watchdog, description: "... and the bench sees its heartbeat stop", kind: eventually, signal: watchdog, band: [1, 1], window: [100, 110], within: {value: 1.5, unit: s}}
  - {id: reboot, description: "power back: the board boots and its heartbeat returns within 0.5 s", kind: time_between, from_event: board_power_on, to_event: watchdog_clear, limit: {value: 0.5, unit: s}}
  - {id: power-off, description: "power cycle: the output is at 0 V", kind: max, signal: psu_v, band: [0, 0.05], window: [201, 209]}
  - {id: power-off-board, description: "... and the board unpowered", kind: max, signal: board_power, band: [0, 0], window: [201, 209]}
  - {id: powered-again, description: "powered again after the cycle", kind: always, signal: board_power, band: [1, 1], window: [211, 400]}
  - {id: voltage-28, description: "28 V at the end", kind: at_end, signal: psu_v, band: [27.95, 28.05]}
  - {id: current-28, description: "28 V into the 12 ohm load: 2.33 A", kind: at_end, signal: psu_a, band: [2.30, 2.37]}
  - {id: mission-goes-on, description: "the rebooted controller flies its dives again", kind: eventually, signal: depth_m, band: [40, 60], window: [215, 400], within: {value: 180, unit: s}}
  - {id: no-fault, description: "no controller fault at the end", kind: at_end, signal: ctrl_faults, band: [0, 0]}
