# DualSPHysics 5.4's own 2D validation case, CaseDambreakVal2D, with its settings: the
# performance issue's reference for speed (docs/performance.md). A 1 m x 2 m water column
# at the left wall of a 4 m x 3 m tank, dp = 0.014 m: 71 x 143 = 10,153 fluid particles
# (x from 0.014 m, z from 0.014 m, spacing dp) and one layer of 715 dynamic boundary
# particles (DBC) at x = 0, x = 4.004 m and z = 0, spacing dp.
# Wendland kernel, h = 1.414 dp (DualSPHysics' coefh 1 in 2D: h = coefh sqrt(2) dp);
# Tait, c0 = 88.3 m/s; artificial viscosity alpha = 0.02; Fourtakas density diffusion,
# delta = 0.1; no filter, no XSPH; Verlet with an Euler step every 40 steps; CFL 0.2.
# DualSPHysics takes 25,035 steps for 1 s of flow (113.5 s on 2 threads of this machine).
schema_version: 1
name: dualsphysics_val2d
dimension: 2
dx: 0.014
h_over_dx: 1.414
lattice: cubic
fluid:
  rho0: 1000
  c0: 88.3
gravity: [0, -9.81]
geometry:
  tank:
    min: [0.0, 0.0]
    max: [4.004, 3.0]
    layers: 1
  fluid_blocks:
    - min: [0.014, 0.014]
      max: [0.995, 2.003]
physics:
  kernel: wendland
  eos: {type: tait, gamma: 7}
  density: continuity
  viscosity: {type: artificial, alpha: 0.02, beta: 0}
  density_filter: none
  density_diffusion: {type: fourtakas, delta: 0.1}
  boundary: {type: dbc, clamp_density_to_rho0: false}
  xsph: none
integrator: {type: verlet, euler_every: 40}
time_step: {type: variable, cfl: 0.2}
end_time: 1.0
output:
  interval: 0.05
  series_interval: 0.005
  fields: [velocity, pressure, density, kind]
