# The thesis' tank 2, Lobovsky et al. (2014), H = 300 mm: a water column 0.6 m long and
# 0.3 m high at the back wall of a tank 1.61 m long; pressure sensors on the downstream
# wall at 3, 15, 30 and 80 mm above the floor.
# Geometry (2D): wall surfaces at x = 0 (back wall), z = 0 (floor) and x = 1.61 m
# (downstream wall, 0.6 m high). Fluid fills [0, 0.6] x [0, 0.3] m: particles at the
# centres of dx cells, dx = 2 mm (H/150; 45,000 fluid particles); the walls' inner rows
# lie dx/2 outside the surfaces (tank.min = -dx/2), two rows dx apart. Resolution: H/150
# runs to 0.8 s in about 6 minutes on 2 cores (the impact target's budget is 10); at H/100
# the first contact's water hammer leaves a spike above the measured band in the 1 ms
# average (docs/validation.md compares H/100, H/120 and H/150; apps/validate/cases.py
# lobovsky_sets() rewrites this scene for another dx).
# Time origin: t = 0 is the release, all at once. The experiment lifted a gate, which
# frees the column from the floor up over a few hundredths of a second (the scene
# features issue adds a gate); docs/validation.md compares the impact times.
# Probes: at the sensors' heights, h = 1.3 dx = 2.6 mm off the wall surface (x = 1.6074 m): with
# DBC the fluid stands about h off the wall particles' surface, so a probe on the surface
# would sit at the edge of the fluid and its Shepard sum would lean on particles up to
# 2h away; at h it is centred on the first fluid layer, as a flush sensor sees it.
# Force: the fluid's force on the downstream wall (its particles above the floor).
# Data: ../shared/reference/lobovsky_2014_H300_sensor2_percentiles.csv (sensor 2, 15 mm:
# 2.5%, median and 97.5% curves over repeated runs, p/(rho g H) against t sqrt(g/H));
# the thesis' table 6.4 (../shared/reference/thesis_front_positions.csv): arrival at the
# water-level probes 0.865, 1.114 and 1.3625 m from the back wall, with alpha = 0.1.
# Scheme: the recommended one of docs/validation.md (Wendland, h = 1.3 dx, Tait,
# c0 = 20 sqrt(g H), artificial viscosity 0.02, Fourtakas diffusion 0.1, DBC, log-law
# wall friction, Verlet).
schema_version: 1
name: lobovsky_h300
dimension: 2
dx: 0.002
h_over_dx: 1.3
lattice: cubic
fluid:
  rho0: 1000
  c0_coefficient: 20
gravity: [0, -9.81]
geometry:
  tank:
    min: [-0.001, -0.001]
    max: [1.611, 0.6]
    layers: 2
  fluid_blocks:
    - min: [0.001, 0.001]
      max: [0.599, 0.299]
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
end_time: 0.8
output:
  interval: 0.05
  series_interval: 0.0001
  fields: [velocity, pressure, density, kind]
measurements:
  front_band: 0.01
  probes:
    - {name: sensor1, position: [1.6074, 0.003]}
    - {name: sensor2, position: [1.6074, 0.015]}
    - {name: sensor3, position: [1.6074, 0.03]}
    - {name: sensor4, position: [1.6074, 0.08]}
  forces:
    - {name: downstream_wall, min: [1.605, 0.0], max: [1.62, 0.61]}
