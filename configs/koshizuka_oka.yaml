# Koshizuka & Oka (1996): a water column L = 0.146 m wide and 2L = 0.292 m high collapses
# in a tank 4L = 0.584 m long (their experiment, which their MPS paper reproduces).
# Geometry (2D): wall surfaces at x = 0 (back wall), z = 0 (floor) and x = 0.584 m (far
# wall). Fluid fills [0, L] x [0, 2L]: particles at the centres of dx cells, dx = L/50 =
# 2.92 mm (5,000 fluid particles); the walls' inner rows lie dx/2 outside the surfaces
# (tank.min = -dx/2), two rows dx apart.
# Time origin: t = 0 is the release, all at once (the experiment removed a plate).
# Data: ../shared/reference/koshizuka_oka_1996_front.csv, Z = x/L against T = t sqrt(2g/L),
# digitised from their figure, to T = 3.1 (t = 0.27 s), before the front reaches the far wall.
# Scheme: the recommended one of docs/validation.md (Wendland, h = 1.3 dx, Tait,
# c0 = 20 sqrt(g H), artificial viscosity 0.02, Fourtakas diffusion 0.1, DBC, log-law
# wall friction, Verlet).
schema_version: 1
name: koshizuka_oka
dimension: 2
dx: 0.00292
h_over_dx: 1.3
lattice: cubic
fluid:
  rho0: 1000
  c0_coefficient: 20
gravity: [0, -9.81]
geometry:
  tank:
    min: [-0.00146, -0.00146]
    max: [0.58546, 0.4]
    layers: 2
  fluid_blocks:
    - min: [0.00146, 0.00146]
      max: [0.14454, 0.29054]
physics:
  kernel: wendland
  eos: {type: tait, gamma: 7}
  density: continuity
  viscosity: {type: artificial, alpha: 0.02, beta: 0}
  density_diffusion: {type: fourtakas, delta: 0.1}
  boundary: dbc
  wall_friction: log_law  # the floor's turbulent shear stress (plugins/friction)
integrator: {type: verlet, euler_every: 20}  # with delta 0.1, 40 is the last that held (sweeps/diffusion_stability.yaml)
time_step: {type: variable, cfl: 0.2}
end_time: 0.3
output:
  interval: 0.05
  series_interval: 0.002
  fields: [velocity, pressure, density, kind]
measurements:
  front_band: 0.02
