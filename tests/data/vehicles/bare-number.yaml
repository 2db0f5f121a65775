# Bad input: hull.a is a bare number, not {value, unit, source}.  Expect
# ESCHEMA at line 8.
format: 1
name: bare-number
title: "bare number"
trim_density: {value: 1025, unit: kg/m^3, source: test}
hull:
  a: 0.3
