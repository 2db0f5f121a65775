# Bad input: hull.a has no 'source'.  Expect ESCHEMA at the key 'a:'
# (line 8).
format: 1
name: missing-source
title: "quantity without a source"
trim_density: {value: 1025, unit: kg/m^3, source: test}
hull:
  a: {value: 0.3, unit: m}
  b: {value: 1.0, unit: m, source: test}
