# The thesis' case 1 as 2D-SPHysics (v2.2) runs its "Case1" example.
# Geometry (SEED-SUMMARY.md, case 1): a 1 m x 2 m water column at the left wall of a
# 4 m x 4 m tank. Fluid x in [0.03, 1.0], z in [0.03, 2.0] on a body-centred (BCC)
# lattice, dx = dz = 0.03 m; h = 0.92 sqrt(dx^2 + dz^2) = 1.3011 dx = 0.03903 m.
# Walls: dynamic boundary particles, two staggered rows continuing the lattice: the
# inner rows (the wall surface) at x = 0.015 m (left), z = 0.015 m (floor) and
# x = 3.99 m (right), the outer rows dx/2 behind them (x = 0, z = 0, x = 4.005 m).
# c0 = 10 sqrt(g 2 m) = 44.3 m/s; Wendland kernel; alpha = 0.3; XSPH eps = 0.5;
# MLS filter every 30 steps; predictor-corrector with the Monaghan & Kos time step,
# CFL 0.2. SPHysics integrates the wall density only every 15th step
# (physics.boundary.density_every = 15): that reproduces its mean pressures (table 6.1)
# within 5%, where walls integrated every step compress under the flow and give 70% more
# at 1.59 s; but then fluid particles slip past the inner wall rows (up to 20 at once,
# which health.max_through_walls' default 10 stops: -1 keeps them, as SPHysics). This
# scene keeps the walls tight (every step); docs/validation.md runs both.
# Variants the validation runs (apps/validate/cases.py), to t = 3.1 s: --set end_time=3.1
# with physics.density_filter.type=shepard (Shepard instead of MLS), physics.viscosity.alpha=0
# (no viscosity), physics.boundary.density_every=15 (walls as SPHysics). Time origin: the column is released at t = 0 (no gate).
# Sources: ../shared/SEED-SUMMARY.md; SPHysics 2D v2.2 Case1. SPHysics has 4322 fluid
# and 801 wall particles; this lattice gives 4290 and 798 (the same column volume).
schema_version: 1
name: dambreak_box
dimension: 2
dx: 0.03
h_over_dx: 1.3011
lattice: bcc
fluid:
  rho0: 1000
  c0: 44.3
gravity: [0, -9.81]
geometry:
  tank:
    min: [0.015, 0.015]
    max: [3.99, 4.0]
    layers: 2
  fluid_blocks:
    - min: [0.03, 0.03]
      max: [1.0, 2.0]
physics:
  kernel: wendland
  eos: {type: tait, gamma: 7}
  density: continuity
  viscosity: {type: artificial, alpha: 0.3, beta: 0}
  density_filter: {type: mls, every: 30}
  boundary: {type: dbc, clamp_density_to_rho0: true}
  xsph: {type: monaghan, eps: 0.5}
integrator: predictor_corrector
time_step: {type: variable, cfl: 0.2}
end_time: 1.5
output:
  interval: 0.05
  series_interval: 0.005
  fields: [velocity, pressure, density, kind]
