# A valid vehicle with every sensor and battery section, in units other
# than the HUG file's.  test_vehicle_file_bad.c edits single lines of a copy of
# it (test_sensor_edits) and asserts line numbers: keep the table in step.
format: 1
name: sensors
title: "Loader test vehicle with sensors and battery"
trim_density: {value: 1025, unit: kg/m^3, source: test}
hull:
  a: {value: 0.3, unit: m, source: test}
  b: {value: 1.0, unit: m, source: test}
  c: {value: 0.5, unit: m, source: test}
  n: {value: 2, unit: "1", source: test}
  theta: {value: 25, unit: deg, source: test}
  d: {value: 0.22, unit: m, source: test}
  a_offset: {value: 0, unit: m, source: test}
  c_offset: {value: 0.05, unit: m, source: test}
masses:
  fixed:
    mass: {value: 45, unit: kg, source: test}
    position: {value: [0, 0, 0.01], unit: m, source: test}
    inertia: {value: [0.03, 0.8, 0.8], unit: kg m^2, source: test}
  moving:
    mass: {value: 7, unit: kg, source: test}
    position: {value: [0, 0, 0.02], unit: m, source: test}
    inertia: {value: [0.01, 0.05, 0.05], unit: kg m^2, source: test}
    travel_min: {value: -30, unit: mm, source: test}
    travel_max: {value: 30, unit: mm, source: test}
    rate: {value: 2, unit: mm/s, source: test}
buoyancy_engine:
  kind: bladder
  min: {value: -450, unit: cc, source: test}
  max: {value: 450, unit: cc, source: test}
  rate: {value: 6, unit: cc/s, source: test}
  stall_pressure: {value: 50, unit: bar, source: test}
  position: {value: [0, 0, 0], unit: m, source: test}
added_mass:
  method: strip
hull_hydrodynamics:
  cd_axial: {value: 0.28, unit: "1", source: test}
  cd_crossflow: {value: 0.6, unit: "1", source: test}
  body_lift: {value: 0.03, unit: "1", source: test}
  body_lift_x: {value: -0.1, unit: m, source: test}
sensors:
  imu:
    period: {value: 20, unit: ms, source: test}
    attitude_noise: {value: 0.002, unit: rad, source: test}
    gyro_noise: {value: 0.001, unit: rad/s, source: test}
    gyro_bias_walk: {value: 10, unit: deg/h/sqrt(h), source: test}
    gyro_bias: {value: 0.1, unit: deg/s, source: test}
    accel_noise: {value: 0.05, unit: m/s^2, source: test}
    latency: {value: 0.004, unit: s, source: test}
  depth:
    period: {value: 4, unit: Hz, source: test}
    noise: {value: 0.5, unit: kPa, source: test}
    quantum: {value: 0.001, unit: dbar, source: test}
    latitude: {value: -0.5, unit: rad, source: test}
    conversion: density
    temperature_surface: {value: 25, unit: °C, source: test}
    temperature_deep: {value: 2.5, unit: degC, source: test}
    thermocline: {value: 50, unit: m, source: test}
    temperature_noise: {value: 0.05, unit: degC, source: test}
    latency: {value: 20, unit: ms, source: test}
  dvl:
    period: {value: 0.5, unit: s, source: test}
    noise: {value: 1, unit: cm/s, source: test}
    min_altitude: {value: 1, unit: m, source: test}
    max_altitude: {value: 30, unit: m, source: test}
    altitude_noise: {value: 50, unit: mm, source: test}
    latency: {value: 0, unit: s, source: test}
  gps:
    period: {value: 0.2, unit: Hz, source: test}
    noise: {value: 500, unit: cm, source: test}
    antenna: {value: [-500, 0, -300], unit: mm, source: test}
    origin_latitude: {value: -33.9, unit: deg, source: test}
    origin_longitude: {value: 151.2, unit: deg, source: test}
    latency: {value: 0.25, unit: s, source: test}
battery:
  energy: {value: 3.6e6, unit: J, source: test}
  voltage_full: {value: 16800, unit: mV, source: test}
  voltage_empty: {value: 12, unit: V, source: test}
  resistance: {value: 0.1, unit: Ω, source: test}
  hotel_power: {value: 2500, unit: mW, source: test}
  pump_efficiency: {value: 0.5, unit: "1", source: test}
  pump_idle_power: {value: 0.012, unit: kW, source: test}
  shifter_power: {value: 4, unit: W, source: test}
  rudder_power: {value: 1.5, unit: W, source: test}
  thruster_power_coefficient: {value: 2e-8, unit: W/rpm^3, source: test}
  thruster_idle_power: {value: 0.5, unit: W, source: test}
