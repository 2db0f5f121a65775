# The simulated bench supply (hugpsu) as the tests drive it: a 60 V / 5 A
# supply on Modbus TCP.  Format: fixtures/instruments/README.md.
format: 1
name: psu-sim
transport:
  rtu: {device: /dev/ttyUSB0, baud: 19200, parity: even, data_bits: 8, stop_bits: 1}
slave_id: 1
response_timeout: 0.5        # s
rating: {voltage: 60, current: 5}   # V, A
functions:
  output:           {kind: coil, address: 0}
  voltage_setpoint: {kind: holding, address: 0, type: u16, scale: 0.01, unit: V}
  current_limit:    {kind: holding, address: 1, type: u16, scale: 0.001, unit: A}
  measured_voltage: {kind: input, address: 0, type: u16, scale: 0.01, unit: V}
  measured_current: {kind: input, address: 1, type: u16, scale: 0.001, unit: A}
  measured_power:   {kind: input, address: 2, type: f32, word_order: low_first, unit: W}
