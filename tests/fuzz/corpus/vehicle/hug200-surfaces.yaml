# The 200-m-class hybrid underwater glider (HUG) of the seed paper
# ("Design and control of hybrid underwater glider").  Body origin: the
# centre of buoyancy of the hull; x forward, y starboard, z down.
#
# Where the paper cannot all be true, this file keeps its geometry and
# Table 2's 35 deg row, and says what follows (README, "What the model does"):
# - lift and pitch moment come from the lifting surfaces (wing, tail fins,
#   rudder: Helmbold lift slopes, lifting-line induced drag and downwash):
#   nothing assumes a moment slope, and the 35 deg glide is stable because of
#   the tail fins (without them it diverges: test_stability);
# - the CFD drag coefficient 0.28 (on the 0.038 m^2 frontal area) would give
#   0.56 m/s horizontal at 35 deg with 0.45 kgf, not Table 2's 0.78 m/s:
#   cd_axial is fitted to that row (hugbench glide --calibrate 35:0.78
#   --thrust 500:0.46), which needs a zero-lift drag of ~0.09;
# - Table 2's angles of attack (5.21 deg at 35 deg, 6.9 deg at 30 deg) imply
#   a lift slope of the whole vehicle (0.088 m^2/rad) below what tail fins
#   that overcome the hull's Munk moment need alone (~0.12 m^2/rad): no
#   stable vehicle of this geometry has them.  These surfaces glide at
#   0.70 deg (35 deg) and 0.85 deg (30 deg);
# - Table 2's 30 deg speed (0.67 m/s) needs the drag coefficient to grow by a
#   third between the rows; with one drag coefficient (the paper's eq. 7)
#   it is 0.77 m/s.
#
# The paper gives no data on the sensors, the battery or the pump: every
# number in `sensors`, `battery` and the pump's rate and stall pressure is
# assumed (the sample rates are the bench's requirements), and says so.
format: 1
name: hug200
title: "Hybrid underwater glider, 1.97 m, 50.5 kg, 200 m class (seed paper)"
trim_density: {value: 998.0237, unit: kg/m^3, source: "derived: Table 1 weight 50.5 kgf / buoyancy 50.6 kgf x 1000 kg/m^3, neutral at zero ballast (fresh water near 21 C, the test tank)"}
hull:
  a: {value: 0.30, unit: m, source: "chosen: elliptical bow (paper: 'elliptical-shaped bow'), Figure 3"}
  b: {value: 0.42, unit: m, source: "chosen: with a, c, theta gives Table 1's length and 50.6 L envelope"}
  c: {value: 1.30, unit: m, source: "chosen: long tapered stern to the thruster, Figure 3"}
  n: {value: 2.0, unit: "1", source: "chosen: ellipse (eq. 1)"}
  theta: {value: 10.25, unit: deg, source: "chosen: envelope volume 50.6 L = Table 1 buoyancy"}
  d: {value: 0.22, unit: m, source: "paper Table 1 diameter"}
  a_offset: {value: 0.0, unit: m, source: "closed nose"}
  c_offset: {value: 0.05, unit: m, source: "chosen: tail truncated at the thruster; length 1.97 m (Table 1)"}
  displaced_volume: {value: 50.6, unit: L, source: "paper Table 1 buoyancy 50.6 kgf at 1000 kg/m^3"}
masses:
  fixed:
    mass: {value: 38.5, unit: kg, source: "derived: Table 1 weight 50.5 kgf less the moving battery"}
    position: {value: [0.0, 0.0, 0.004], unit: m, source: "assumed: centre of gravity 5.9 mm below the centre of buoyancy in all"}
    inertia: {value: [0.25, 9.0, 9.0], unit: kg m^2, source: "assumed: 1.97 m x 0.22 m tube with the mass toward mid-body"}
  moving:
    mass: {value: 12.0, unit: kg, source: "assumed: battery pack on the mass shifter (Figure 1)"}
    position: {value: [0.0, 0.0, 0.012], unit: m, source: "assumed: below the axis"}
    inertia: {value: [0.03, 0.15, 0.15], unit: kg m^2, source: "assumed: 0.4 m battery pack"}
    travel_min: {value: -100, unit: mm, source: "assumed"}
    travel_max: {value: 100, unit: mm, source: "assumed"}
    rate: {value: 5, unit: mm/s, source: "assumed: lead-screw shifter"}
buoyancy_engine:
  kind: bladder
  min: {value: -450, unit: cc, source: "paper Table 2 dischargeable volume"}
  max: {value: 450, unit: cc, source: "paper Table 2 dischargeable volume"}
  rate: {value: 10, unit: cc/s, source: "assumed: 900 cc reversal in 90 s at the surface"}
  stall_pressure: {value: 6, unit: MPa, source: "assumed: the paper gives no pump data; pumping out stops at 6 MPa (~600 m), so that at 200 m (2.0 MPa, the HUG's class depth) the outflow is about 2/3 of the surface rate"}
  position: {value: [0.0, 0.0, 0.0], unit: m, source: "paper: buoyancy engine at the middle section of the hull"}
added_mass:
  method: strip
hull_hydrodynamics:
  cd_axial: {value: 0.089937, unit: "1", source: "calibrated: Table 2's 35 deg dive at 0.78 m/s (see the header); the paper's CFD gives 0.28"}
  cd_crossflow: {value: 0.6, unit: "1", source: "assumed: cross-flow drag of circular sections, Hoerner"}
  body_lift: {value: 0.03, unit: "1", source: "paper eq. 22, Hoerner & Borst for length/diameter near 10"}
  body_lift_x: {value: -0.19, unit: m, source: "derived: geometric centre of the hull relative to its centre of buoyancy (eq. 23 x_c)"}
wing:
  # a lifting surface from its planform: lift slope by Helmbold's equation,
  # induced drag by lifting-line theory, no polar and no pitch moment given
  area: {value: 0.104, unit: m^2, source: "assumed: 1.04 m span x 0.10 m mean chord (the paper gives the span only)"}
  span: {value: 1.04, unit: m, source: "paper Table 1 width"}
  sweep: {value: 25, unit: deg, source: "paper: wings with a sweep angle of 25 deg"}
  position: {value: [-0.05, 0.0, 0.0], unit: m, source: "paper: wings at the centre of the hull; aerodynamic centre 5 cm behind the centre of buoyancy (assumed)"}
  cd0: {value: 0.01, unit: "1", source: "assumed: profile drag of a thin symmetric section near Re 1e5 (Hoerner, Fluid-Dynamic Drag, ch. 2)"}
  stall: {value: 15, unit: deg, source: "assumed: aspect ratio 10.4 at Re 1e5"}
tail:
  # horizontal tail fins: the pitch stability (Munk moment of the hull against
  # the fins' lift behind the centre of gravity); the paper shows no fins
  area: {value: 0.06, unit: m^2, source: "assumed: two fins, 0.46 m tip to tip x 0.13 m chord; sized for a static margin of 50 mm (2.6 % of the length) in the 35 deg dive: hugbench glide --modes (README, 'Stability')"}
  span: {value: 0.46, unit: m, source: "assumed: tip to tip, inside the 1.04 m width"}
  sweep: {value: 0, unit: deg, source: "assumed"}
  position: {value: [-0.85, 0.0, 0.0], unit: m, source: "assumed: at the stern with the rudder"}
  cd0: {value: 0.01, unit: "1", source: "assumed: as the wing's section"}
  stall: {value: 15, unit: deg, source: "assumed"}
rudder:
  area: {value: 0.05, unit: m^2, source: "assumed: all-moving vertical tail 0.25 m x 0.20 m (Table 1 height 0.58 m); sized for directional stability against the Munk moment"}
  span: {value: 0.25, unit: m, source: "assumed"}
  sweep: {value: 0, unit: deg, source: "assumed"}
  position: {value: [-0.85, 0.0, -0.2], unit: m, source: "assumed: at the stern, above the axis"}
  cd0: {value: 0.01, unit: "1", source: "assumed: as the wing's section"}
  max: {value: 30, unit: deg, source: "assumed"}
  rate: {value: 20, unit: deg/s, source: "assumed: servo"}
  stall: {value: 25, unit: deg, source: "assumed"}
thruster:
  kt: {value: 2.347841e-6, unit: N/rpm^2, source: "calibrated: Figure 19, 0.46 m/s at 500 rpm in level flight"}
  kq: {value: 0.0, unit: N m/rpm^2, source: "assumed: reaction torque neglected (no data)"}
  tau: {value: 0.5, unit: s, source: "assumed: first-order rpm lag of the motor"}
  max: {value: 2000, unit: rpm, source: "paper: 500 rpm is 25 % of the maximum, 2000 rpm"}
  position: {value: [-1.18, 0.0, 0.0], unit: m, source: "derived: stern end of the hull on the axis"}
sensors:
  imu:
    period: {value: 100, unit: Hz, source: "assumed: the bench's requirement (IMU at 100 Hz); the paper names no IMU"}
    attitude_noise: {value: 0.1, unit: deg, source: "assumed: MEMS AHRS, roll/pitch/heading noise per sample"}
    gyro_noise: {value: 0.02, unit: deg/s, source: "assumed: mid-grade MEMS gyro, per sample at 100 Hz"}
    gyro_bias_walk: {value: 0.002, unit: deg/s/sqrt(s), source: "assumed: MEMS gyro rate random walk"}
    gyro_bias: {value: 0.05, unit: deg/s, source: "assumed: MEMS gyro turn-on bias, 1 sigma"}
    accel_noise: {value: 0.02, unit: m/s^2, source: "assumed: MEMS accelerometer, ~2 mg per sample"}
    latency: {value: 5, unit: ms, source: "assumed: AHRS filter and bus delay"}
  depth:
    period: {value: 10, unit: Hz, source: "assumed: the bench's requirement (depth at 10 Hz); the paper names no pressure sensor"}
    noise: {value: 0.02, unit: m of water, source: "assumed: 2 cm of water, 1 sigma, for a 200 m class transducer"}
    quantum: {value: 1, unit: mbar, source: "assumed: 1 mbar output resolution (~1 cm of water)"}
    latitude: {value: 35.1, unit: deg, source: "assumed: the plant's default site; the paper names none (UNESCO depth changes by about 0.5 % from the equator to a pole)"}
    # the HUG is trimmed for fresh water (trim_density, Table 1): its depth
    # sensor converts with that density; UNESCO 1983 is for sea water and would
    # read 2.7 % shallow here
    conversion: density
    temperature_surface: {value: 18, unit: degC, source: "assumed: temperate sea surface"}
    temperature_deep: {value: 4, unit: degC, source: "assumed: deep water"}
    thermocline: {value: 100, unit: m, source: "assumed: e-folding depth of the temperature profile"}
    temperature_noise: {value: 0.01, unit: degC, source: "assumed: thermistor in the pressure sensor"}
    latency: {value: 10, unit: ms, source: "assumed: transducer conversion and bus delay"}
  dvl:
    period: {value: 5, unit: Hz, source: "assumed: the bench's requirement (DVL at 5 Hz); the paper's Figure 19 log is sampled at 0.03 s, which does not give the DVL's ping rate"}
    noise: {value: 5, unit: mm/s, source: "assumed: the bench's requirement; small-DVL single-ping noise"}
    min_altitude: {value: 0.5, unit: m, source: "assumed: the bench's requirement (bottom lock from 0.5 m)"}
    max_altitude: {value: 80, unit: m, source: "assumed: the bench's requirement (bottom lock to 80 m)"}
    altitude_noise: {value: 2, unit: cm, source: "assumed: range noise of the beams"}
    latency: {value: 50, unit: ms, source: "assumed: ping processing and bus delay"}
  gps:
    period: {value: 1, unit: Hz, source: "assumed: the bench's requirement (GPS at 1 Hz)"}
    noise: {value: 2, unit: m, source: "assumed: horizontal 1 sigma of a small GPS receiver"}
    antenna: {value: [-0.6, 0.0, -0.25], unit: m, source: "assumed: on a mast aft of the wings, 0.25 m above the axis; the paper shows a GPS/communication antenna (Figure 1) without its position"}
    origin_latitude: {value: 35.1, unit: deg, source: "assumed: the plant's default site; the paper names none"}
    origin_longitude: {value: 129.0, unit: deg, source: "assumed: the plant's default site; the paper names none"}
    latency: {value: 100, unit: ms, source: "assumed: receiver fix latency"}
battery:
  energy: {value: 1.8, unit: kWh, source: "assumed: the 12 kg Li-ion pack on the shifter (masses.moving) at ~150 Wh/kg"}
  voltage_full: {value: 29.4, unit: V, source: "assumed: 7S Li-ion, 4.2 V per cell"}
  voltage_empty: {value: 21.0, unit: V, source: "assumed: 7S Li-ion, 3.0 V per cell"}
  resistance: {value: 50, unit: mohm, source: "assumed: 7S pack of parallel cells, with wiring and connectors"}
  hotel_power: {value: 8, unit: W, source: "assumed: control board ~2 W, DVL ~4 W, IMU and depth sensor ~1 W, GPS/radio ~1 W"}
  pump_efficiency: {value: 0.3, unit: "1", source: "assumed: motor-driven oil pump (Figure 16), hydraulic p dV/dt over electric power"}
  pump_idle_power: {value: 10, unit: W, source: "assumed: pump motor losses while it runs"}
  shifter_power: {value: 5, unit: W, source: "assumed: lead-screw mass shifter motor while it moves"}
  rudder_power: {value: 2, unit: W, source: "assumed: rudder servo while it moves"}
  thruster_power_coefficient: {value: 4.3e-9, unit: W/rpm^3, source: "derived: at the Figure 19 point, thrust kt n^2 = 0.35 N at 0.46 m/s and 500 rpm, over an assumed 30 % propeller x motor efficiency: 1.403488e-6 x 0.46 / 500 / 0.3 = 4.3e-9 (P = k n^3: 0.54 W at 500 rpm, 34 W at 2000 rpm)"}
  thruster_idle_power: {value: 1, unit: W, source: "assumed: motor controller while the motor turns"}
