# Bad input: YAML syntax error, a flow mapping not closed before the next
# key (line 9).  Expect EPARSE.
format: 1
name: syntax-error
title: "broken YAML"
trim_density: {value: 1025, unit: kg/m^3, source: test}
hull:
  a: {value: 0.3, unit: m, source: test
  b: {value: 1.0, unit: m, source: test}
