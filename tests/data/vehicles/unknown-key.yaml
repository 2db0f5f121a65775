# Bad input: 'diameter' is not a hull key (it is 'd').  Expect ESCHEMA at
# line 13.
format: 1
name: unknown-key
title: "misspelt hull key"
trim_density: {value: 1025, unit: kg/m^3, source: test}
hull:
  a: {value: 0.3, unit: m, source: test}
  b: {value: 1.0, unit: m, source: test}
  c: {value: 0.5, unit: m, source: test}
  n: {value: 2, unit: "1", source: test}
  theta: {value: 25, unit: deg, source: test}
  diameter: {value: 0.22, unit: m, source: test}
  a_offset: {value: 0, unit: m, source: test}
  c_offset: {value: 0, unit: m, source: test}
