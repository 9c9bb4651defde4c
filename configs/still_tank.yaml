# A still water tank: 0.5 m of water at rest in a 1 m wide tank, hydrostatic start.
# It must stay still, with hydrostatic pressure below its free surface: the basic
# check of the pressure field and of the dynamic boundary walls (tests/test_still_tank.cpp).
# Geometry: inner wall rows at x = 0 and 1.0 m, floor at z = 0; fluid x in
# [dx, 1 - dx], z in [dx, 0.5] on a cubic lattice, dx = 0.02 m (one dx from each wall
# row, as the dam break's lattice). Time origin: t = 0 at rest.
schema_version: 1
name: still_tank
dimension: 2
dx: 0.02
h_over_dx: 2.0
lattice: cubic
fluid:
  rho0: 1000
  c0_coefficient: 10   # c0 = 10 sqrt(g H), H = 0.5 m: 22.1 m/s
geometry:
  tank:
    min: [0.0, 0.0]
    max: [1.0, 1.0]
    layers: 3
  fluid_blocks:
    - min: [0.02, 0.02]
      max: [0.98, 0.5]
physics:
  kernel: wendland
  eos: tait
  viscosity: {type: artificial, alpha: 0.1}
  density_filter: {type: mls, every: 30}
  boundary: dbc
  xsph: none
integrator: predictor_corrector
time_step: {type: variable, cfl: 0.2}
end_time: 2.0
output:
  interval: 0.1
