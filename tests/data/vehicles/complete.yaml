# A small, complete, valid vehicle for the loader tests: every section, and
# many of the accepted units.  test_vehicle_file_bad.c edits single lines of a
# copy of it and asserts line numbers: keep the table there in step.
format: 1
name: complete
title: "Loader test vehicle"
trim_density: {value: 1.025, unit: g/cm^3, source: test}
contact_stiffness: {value: 5, unit: kN/m, source: test}
hull:
  a: {value: 30, unit: cm, source: test}
  b: {value: 1.0, unit: m, source: test}
  c: {value: 0.5, unit: m, source: test}
  n: {value: 2, unit: "1", source: test}
  theta: {value: 25, unit: deg, source: test}
  d: {value: 220, unit: mm, source: test}
  a_offset: {value: 0, unit: m, source: test}
  c_offset: {value: 0.05, unit: m, source: test}
masses:
  fixed:
    mass: {value: 45, unit: kg, source: test}
    position: {value: [0, 0, 10], unit: mm, source: test}
    inertia: {value: [300, 8000, 8000], unit: kg cm^2, source: test}
  moving:
    mass: {value: 7, unit: kg, source: test}
    position: {value: [0, 0, 0.02], unit: m, source: test}
    inertia: {value: [0.01, 0.05, 0.05], unit: kg*m^2, source: test}
    travel_min: {value: -30, unit: mm, source: test}
    travel_max: {value: 30, unit: mm, source: test}
    rate: {value: 2, unit: mm/s, source: test}
buoyancy_engine:
  kind: bladder
  min: {value: -450, unit: cc, source: test}
  max: {value: 450, unit: cc, source: test}
  rate: {value: 6, unit: cc/s, source: test}
  position: {value: [0.6, 0, 0], unit: m, source: test}
added_mass:
  method: strip
hull_hydrodynamics:
  cd_axial: {value: 0.28, unit: "1", source: test}
  cd_crossflow: {value: 0.6, unit: "1", source: test}
  body_lift: {value: 0.03, unit: "1", source: test}
  body_lift_x: {value: -0.1, unit: m, source: test}
  quadratic_damping: {value: [0, 0, 0, 1, 2, 3], unit: SI, source: test}
wing:
  area: {value: 1200, unit: cm^2, source: test}
  span: {value: 1.2, unit: m, source: test}
  sweep: {value: 25, unit: deg, source: test}
  position: {value: [0.1, 0, 0], unit: m, source: test}
  cl2: {value: 0.0002, unit: 1/deg^2, source: test}
  cd0: {value: 0.01, unit: "1", source: test}
  cd2: {value: 0.8, unit: 1/rad^2, source: test}
  cm1: {value: -0.01, unit: 1/deg, source: test}
rudder:
  area: {value: 0.01, unit: m^2, source: test}
  span: {value: 0.15, unit: m, source: test}
  position: {value: [-0.8, 0, 0], unit: m, source: test}
  max: {value: 30, unit: deg, source: test}
  rate: {value: 20, unit: deg/s, source: test}
thruster:
  kt: {value: 2e-6, unit: N/rpm^2, source: test}
  kq: {value: 1e-8, unit: N m/rpm^2, source: test}
  tau: {value: 200, unit: ms, source: test}
  max: {value: 1500, unit: rpm, source: test}
  position: {value: [-0.9, 0, 0], unit: m, source: test}
contact_friction: {value: 0.4, unit: "1", source: test}
