# Bad input: the hull has no 'd' (maximum diameter).  Expect ESCHEMA,
# reported at the key of the enclosing mapping, 'hull:' (line 7).
format: 1
name: missing-field
title: "hull without a diameter"
trim_density: {value: 1025, unit: kg/m^3, source: test}
hull:
  a: {value: 0.3, unit: m, source: test}
  b: {value: 1.0, unit: m, source: test}
  c: {value: 0.5, unit: m, source: test}
  n: {value: 2, unit: "1", source: test}
  theta: {value: 25, unit: deg, source: test}
  a_offset: {value: 0, unit: m, source: test}
  c_offset: {value: 0, unit: m, source: test}
masses:
