# The performance issue's scaling case (docs/performance.md, `sph bench`): a 3D dam break
# on a cubic lattice with the plainest complete scheme: Wendland, h = 1.3 dx (about 92
# neighbours), Tait, artificial viscosity, continuity, DBC walls (two layers), the
# predictor-corrector (two right-hand sides per step), no filter, no XSPH.
# A 1 m x 1 m x 2 m column in a 4 m x 1 m x 3 m tank; `sph bench -n N` scales dx to N particles.
schema_version: 1
name: bench_lattice_3d
dimension: 3
dx: 0.04
h_over_dx: 1.3
lattice: cubic
fluid:
  rho0: 1000
  c0_coefficient: 10
gravity: [0, 0, -9.81]
geometry:
  tank:
    min: [0.0, 0.0, 0.0]
    max: [4.0, 1.0, 3.0]
    layers: 2
  fluid_blocks:
    - min: [0.04, 0.04, 0.04]
      max: [1.0, 0.96, 2.0]
physics:
  kernel: wendland
  eos: tait
  density: continuity
  viscosity: {type: artificial, alpha: 0.1}
  density_filter: none
  boundary: dbc
  xsph: none
integrator: predictor_corrector
time_step: {type: variable, cfl: 0.2}
end_time: 1.0
output:
  interval: 0.1
  series_interval: 0.01
