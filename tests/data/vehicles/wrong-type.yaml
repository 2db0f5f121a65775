# Bad input: hull.b has text where a number belongs.  Expect ESCHEMA at
# line 9.
format: 1
name: wrong-type
title: "text for a number"
trim_density: {value: 1025, unit: kg/m^3, source: test}
hull:
  a: {value: 0.3, unit: m, source: test}
  b: {value: one metre, unit: m, source: test}
  c: {value: 0.5, unit: m, source: test}
