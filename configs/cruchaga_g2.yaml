# The thesis' tank 1 after Cruchaga, Celentano & Tezduyar (2007), geometry 2: a column 0.114 m wide and 0.228 m high (the thesis does not dimension it: our working assumption, ../shared/reference/README.md),
# in a tank 0.42 m long.
# Geometry (2D): wall surfaces at x = 0 (back wall), z = 0 (floor) and x = 0.42 m (far
# wall). Fluid fills [0, 0.114] x [0, 0.228] m: particles at the centres of dx cells,
# dx = 2.28 mm (0.114 m / 50; 5000 fluid particles); the walls' inner rows lie dx/2
# outside the surfaces (tank.min = -dx/2), two rows dx apart.
# Time origin: t = 0 is the release, all at once.
# Data: the thesis' table (../shared/reference/thesis_front_positions.csv, case
# cruchaga_g2): the experiment's front at t = 0.1 and 0.2 s and 2D-SPHysics' result, with
# alpha = 0.2 and 0.3 (docs/validation.md runs both: --set physics.viscosity.alpha=0.3).
# No public data file of the experiment exists.
# Scheme: the recommended one of docs/validation.md (Wendland, h = 1.3 dx, Tait,
# c0 = 20 sqrt(g H), Fourtakas diffusion 0.1, DBC, log-law wall friction, Verlet) with
# the thesis' alpha.
schema_version: 1
name: cruchaga_g2
dimension: 2
dx: 0.00228
h_over_dx: 1.3
lattice: cubic
fluid:
  rho0: 1000
  c0_coefficient: 20
gravity: [0, -9.81]
geometry:
  tank:
    min: [-0.00114, -0.00114]
    max: [0.42114, 0.3]
    layers: 2
  fluid_blocks:
    - min: [0.00114, 0.00114]
      max: [0.11286, 0.22686]
physics:
  kernel: wendland
  eos: {type: tait, gamma: 7}
  density: continuity
  viscosity: {type: artificial, alpha: 0.2, beta: 0}
  density_diffusion: {type: fourtakas, delta: 0.1}
  boundary: dbc
  wall_friction: log_law  # the floor's turbulent shear stress (plugins/friction)
integrator: {type: verlet, euler_every: 20}  # with delta 0.1, 40 is the last that held (sweeps/diffusion_stability.yaml)
time_step: {type: variable, cfl: 0.2}
end_time: 0.25
output:
  interval: 0.05
  series_interval: 0.002
  fields: [velocity, pressure, density, kind]
measurements:
  front_band: 0.01
