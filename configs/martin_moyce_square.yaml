# Martin & Moyce (1952), the square column: a water column of width a = 2.25 in = 0.05715 m
# and height a collapses onto a dry horizontal runway against a back wall.
# Geometry (2D): wall surfaces at x = 0 (back wall) and z = 0 (floor); the runway ends
# at a far wall at x = 0.5 m (8.7 a), beyond the record (Z = 5 at T = 3.3,
# t = 0.25 s). Fluid fills [0, a] x [0, a]: particles at the centres of dx cells,
# dx = a/40 = 1.42875 mm (1,600 fluid particles); the walls' inner rows lie dx/2
# outside the surfaces (tank.min = -dx/2), two rows dx apart.
# Time origin: t = 0 is the release, all at once. The experiment burst a paper diaphragm,
# which takes a few ms to clear the column: the simulation runs ahead of it
# (docs/validation.md says by how much).
# Measurements: front = largest x of fluid within 5 mm of the floor; the joined front
# ignores droplets beyond one kernel support; the residual column at the back wall.
# Data: ../shared/reference/martin_moyce_1952_square.csv (Z = x/a against T = t sqrt(g/a)).
# Scheme: the recommended one of docs/validation.md (Wendland, h = 1.3 dx, Tait,
# c0 = 20 sqrt(g H), artificial viscosity 0.02, Fourtakas diffusion 0.1, DBC, log-law
# wall friction, Verlet).
schema_version: 1
name: martin_moyce_square
dimension: 2
dx: 0.00142875
h_over_dx: 1.3
lattice: cubic
fluid:
  rho0: 1000
  c0_coefficient: 20
gravity: [0, -9.81]
geometry:
  tank:
    min: [-0.000714375, -0.000714375]
    max: [0.500714375, 0.12]
    layers: 2
  fluid_blocks:
    - min: [0.000714375, 0.000714375]
      max: [0.056435625, 0.056435625]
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
end_time: 0.27
output:
  interval: 0.05
  series_interval: 0.002
  fields: [velocity, pressure, density, kind]
measurements:
  front_band: 0.005
