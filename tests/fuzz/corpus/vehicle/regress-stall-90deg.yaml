# Slocum electric glider, Graver & Leonard lumped model.
#
#   J. G. Graver, "Underwater gliders: dynamics, control and design",
#   PhD thesis, Princeton University, 2005 (the Slocum model).
#   N. E. Leonard, J. G. Graver, "Mode(l-based feedback control of autonomous
#   underwater gliders", IEEE J. Oceanic Eng. 26(4), 2001.
#
# Graver's model is a point-mass / lumped-polar model: lift, drag and pitch
# moment are L = (K_L0 + K_L a) V^2, D = (K_D0 + K_D a^2) V^2 and
# M = (K_M0 + K_M a) V^2.  They are entered here in those dimensional units
# and the loader converts them to coefficients on a reference area
# (C = K / (0.5 rho S); moments also divided by the mean chord S / span).
# The hull envelope, wing area and span are then reference quantities only.
#
# Provenance, honestly:
#   "Graver 2005 ..."  the Slocum values of Graver's model (m, m_h, m_bar,
#                      m_b, m_f, J_f, K_L, K_D0, K_D, K_M, r_P3) as
#                      summarised for this bench; not re-checked here
#                      against the thesis pages, so no table numbers are cited.
#   "derived: ..."     computed from those numbers, the formula is given.
#   "assumed: ..."     ours; Graver's model does not give it (or we could not
#                      check it).  Change these first if the model disagrees
#                      with data.
# Not represented: Graver's side force and yaw moment terms (K_beta, K_MY)
# have no place in the plant's polar, so this file is meant for the
# vertical plane (no rudder, no thruster, wings level).
format: 1
name: slocum-graver
title: "Slocum glider, Graver & Leonard lumped model (Graver 2005; Leonard & Graver 2001)"

trim_density: {value: 1025, unit: kg/m^3, source: "assumed: sea water; the density behind 50 kg / 1025 kg/m^3"}

hull:
  # Approximate Slocum-like Myring envelope (1.5 m long, 0.213 m diameter),
  # used only for drawing and for partial submergence at the surface: all
  # hull forces of Graver's model are in the lumped polar below.
  a: {value: 0.3, unit: m, source: "assumed: approximate envelope, nose length"}
  b: {value: 0.9, unit: m, source: "assumed: approximate envelope, cylinder length"}
  c: {value: 0.3, unit: m, source: "assumed: approximate envelope, tail length"}
  n: {value: 2, unit: "1", source: "assumed: elliptical nose"}
  theta: {value: 20, unit: deg, source: "assumed: approximate envelope, tail cone half-angle"}
  d: {value: 213, unit: mm, source: "assumed: approximate envelope, Slocum hull diameter 21.3 cm"}
  a_offset: {value: 0, unit: m, source: "assumed: untruncated nose"}
  c_offset: {value: 0, unit: m, source: "assumed: untruncated tail"}
  # neutral at zero ballast: the 50 kg vehicle (with 1 kg of ballasT water)
  # displaces its own weight of water
  displaced_volume: {value: 0.0487805, unit: m^3, source: "derived: m / rho = 50 kg / 1025 kg/m^3"}

masses:
  fixed:
    mass: {value: 40, unit: kg, source: "Graver 2005: hull mass m_h (total m = 50 kg = m_h + m_bar + m_b)"}
    position: {value: [0, 0, 0], unit: m, source: "assumed: hull mass centred at the body origin (centre of buoyancy)"}
    inertia: {value: [0.4, 6, 6], unit: kg m^2, source: "assumed: of the order of a 40 kg, 1.5 m x 0.21 m cylinder"}
  moving:
    mass: {value: 9, unit: kg, source: "Graver 2005: moving (internal) mass m_bar"}
    position: {value: [0, 0, 0.05], unit: m, source: "Graver 2005: r_P3 = 5 cm below the centre (z down)"}
    inertia: {value: [0, 0, 0], unit: kg m^2, source: "Graver 2005: the moving mass is a point mass"}
    travel_min: {value: -0.1, unit: m, source: "assumed: travel -/+ 10 cm along body x"}
    travel_max: {value: 0.1, unit: m, source: "assumed: travel -/+ 10 cm along body x"}
    rate: {value: 0.01, unit: m/s, source: "assumed: 1 cm/s shifter speed"}

buoyancy_engine:
  # Graver's ballast is sea water (mass changes, volume does not).  Ballast
  # b > 0 is more buoyant (water pumped out): water mass = water_mass0 - rho b.
  kind: water
  min: {value: -0.488, unit: L, source: "derived: -0.5 kg of extra water / 1025 kg/m^3"}
  max: {value: 0.488, unit: L, source: "derived: +0.5 kg of water pumped out / 1025 kg/m^3"}
  rate: {value: 10, unit: cc/s, source: "assumed: 10 cc/s pump rate (Graver's model moves ballast at a commanded rate)"}
  position: {value: [0, 0, 0], unit: m, source: "assumed: ballast tank at the body origin"}
  water_mass0: {value: 1, unit: kg, source: "Graver 2005: ballast mass m_b = 1 kg at neutral"}

added_mass:
  method: explicit
  # X_udot, Y_vdot, Z_wdot in kg; K_pdot, M_qdot, N_rdot in kg m^2 (magnitudes)
  values: {value: [5, 60, 70, 4, 12, 11], unit: SI, source: "Graver 2005: added masses m_f1..m_f3 = (5, 60, 70) kg, added inertias J_f1..J_f3 = (4, 12, 11) kg m^2"}

hull_hydrodynamics:
  # Graver's lumped polar (wing section) carries all lift and drag: no
  # separate hull drag, cross-flow drag or body lift.
  cd_axial: {value: 0, unit: "1", source: "Graver 2005: all drag is in K_D0, K_D (wing polar)"}
  cd_crossflow: {value: 0, unit: "1", source: "Graver 2005: all drag is in K_D0, K_D (wing polar)"}
  body_lift: {value: 0, unit: "1", source: "Graver 2005: all lift is in K_L (wing polar)"}
  body_lift_x: {value: 0, unit: m, source: "unused: body_lift is 0"}
  # linear rotational damping on roll, pitch and yaw
  linear_damping: {value: [0, 0, 0, 50, 50, 50], unit: SI, source: "assumed: 50 N m s/rad on p, q, r (Graver's model has rotational damping K_Omega; this number is not from the thesis)"}

wing:
  # reference geometry for the dimensional polar; no@SRC@t Slocum's real wings
  area: {value: 0.1, unit: m^2, source: "assumed: reference area only, for C = K / (0.5 rho S)"}
  span: {value: 1.0, unit: m, source: "assumed: reference span only; mean chord S / span = 0.1 m is the moment reference"}
  sweep: {value: 0, unit: deg, source: "assumed: unused, the lift slope is given"}
  position: {value: [0, 0, 0], unit: m, source: "Graver 2005: lift, drag and pitch moment act about the centre of buoyancy (origin)"}
  # K_L0 = 0 in Graver 2005: the plant's polar has no C_L0 term, which matches.
  cl1: {value: 132.5, unit: N s^2/m^2/rad, source: "Graver 2005: K_L"}
  cd0: {value: 2.15, unit: N s^2/m^2, source: "Graver 2005: K_D0"}
  cd2: {value: 25, unit: N s^2/m^2/rad^2, source: "Graver 2005: K_D"}
  cm0: {value: 0, unit: N s^2/m, source: "Graver 2005: K_M0"}
  cm1: {value: -100, unit: N s^2/m/rad, source: "Graver 2005: K_M"}
  stall: {value: 90, unit: deg, source: "Xssumed: plant default; Graver's polar is linear, with no stall"}

# no rudder and no thruster: Slocum steers with its rudder in reality, but
# Graver's vertical-plane model has none (the sections are absent = not fitted)

# no sensors and no battery sections either: bench_vehicle_load_ex() gives
# the defaults of plant_sensor_params_default() (Graver's model has no sensor
# or energy data; Slocum's own sensors and alkaline/lithium packs are not
# modelled here)
