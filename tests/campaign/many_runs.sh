#!/bin/sh
# many_runs.sh SCENARIO SAMPLES: prints a campaign of 16 parameters over
# SCENARIO (tests/set/short.yaml or a copy): two grids of 10 values and 14
# dispersions (uniform, normal, truncnormal; values and factors; scenario
# and vehicle keys), 100 x SAMPLES runs.  For loader_scale.sh and
# bench/perf/campaign_load_bench.sh.
cat <<EOT
format: 1
id: many-runs
seed: 1
samples: $2
scenarios: [$1]
parameters:
  - {key: environment.density, values: [995, 996, 997, 998, 999, 1000, 1001, 1002, 1003, 1004]}
  - {key: initial.depth, values: [0.1 m, 0.2 m, 0.3 m, 0.4 m, 0.5 m, 0.6 m, 0.7 m, 0.8 m, 0.9 m, 1 m]}
  - {key: environment.seabed, dist: uniform, lo: 0.9 km, hi: 1.1 km}
  - {key: 'environment.current[0].north', dist: normal, mean: 0.1, sd: 0.02}
  - {key: 'environment.current[0].east', dist: normal, mean: 0, sd: 0.02}
  - {key: duration, dist: uniform, lo: 55 s, hi: 65 s}
  - {key: 'timeline[0].at', dist: uniform, lo: 20 s, hi: 40 s}
  - {key: 'timeline[0].params.bias_deg_s', dist: uniform, lo: 0.3, hi: 0.7}
  - {key: 'checks[max-depth].band[1]', dist: uniform, lo: 200, hi: 210}
  - {key: 'checks[heading].band[1]', dist: uniform, lo: 350, hi: 360}
  - {key: vehicle.hull_hydrodynamics.cd_axial, dist: uniform, lo: '*0.8', hi: '*1.2'}
  - {key: vehicle.masses.moving.mass, dist: uniform, lo: '*0.95', hi: '*1.05'}
  - {key: vehicle.buoyancy_engine.rate, dist: uniform, lo: '*0.9', hi: '*1.1'}
  - {key: vehicle.masses.fixed.mass, dist: truncnormal, mean: '*1', sd: '*0.01', lo: '*0.98', hi: '*1.02'}
  - {key: vehicle.masses.moving.rate, dist: uniform, lo: '*0.9', hi: '*1.1'}
  - {key: vehicle.buoyancy_engine.stall_pressure, dist: uniform, lo: '*0.9', hi: '*1.1'}
EOT
