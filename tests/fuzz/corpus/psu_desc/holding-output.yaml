# The simulated bench supply (hugpsu) as the tests drive it: a 60 V / 5 A
# supply on Modbus TCP.  Format: fixtures/instruments/README.md.
format: 1
name: psu-sim
transport:
  tcp: {host: 127.0.0.1, port: 5020}
slave_id: 1
response_timeout: 0.5        # s
rating: {voltage: 60, current: 5}   # V, A
functions:
  output:           {kind: holding, address: 10, type: u16}
  voltage_setpoint: {kind: holding, address: 0, type: s32, word_order: high_first, scale: 0.001, offset: 0.5, unit: V}
  current_limit:    {kind: holding, address: 1, type: u16, scale: 0.001, unit: A}
  measured_voltage: {kind: input, address: 0, type: u16, scale: 0.01, unit: V}
  measured_current: {kind: input, address: 1, type: u16, scale: 0.001, unit: A}
  measured_power:   {kind: input, address: 2, type: f32, word_order: high_first, unit: W}
