# Bad input: hull.b given twice (lines 9 and 10).  Expect ESCHEMA at line 10.
format: 1
name: duplicate-key
title: "duplicate key"
trim_density: {value: 1025, unit: kg/m^3, source: test}
hull:
  a: {value: 0.3, unit: m, source: test}
  b: {value: 1.0, unit: m, source: test}
  c: {value: 0.5, unit: m, source: test}
  b: {value: 1.1, unit: m, source: test}
