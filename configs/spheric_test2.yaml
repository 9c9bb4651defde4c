# SPHERIC benchmark test 2 (Issa & Violeau 2006): the MARIN 3D dam break against a box
# (Kleefsman et al. 2005). Data: ../shared/reference/spheric_test2_kleefsman_2005.csv
# (its header gives the geometry; heights H1-H4 there are in physical order).
# Geometry (x from the wall on the box side, y across, z up; wall surfaces at x = 0 and
# 3.22 m, y = 0 and 1 m, z = 0; open roof, walls 1 m high): cubic lattice, dx = 0.02 m,
# two wall rows, the inner rows dx/2 outside the surfaces (tank.min = -dx/2).
# Water: the reservoir x in [1.992, 3.22] m, full width, 0.55 m deep, as particles at the
# centres of dx cells counted from the far wall: 61 x 50 x 27 = 82,350 particles filling
# x in [2.0, 3.22], z in [0, 0.54] m (the measured H4 at t = 0 is 0.547 m).
# Box: 0.161 x 0.403 x 0.161 m on the floor, x in [0.6635, 0.8245], y in [0.2985, 0.7015]
# (centred across the tank), as outer particle rows dx/2 inside its faces on the lattice
# (8 x 20 x 8 rows): the upstream face at x = 0.8245 m as measured, the downstream one at
# 0.6645 m, the sides at y = 0.3 and 0.7 m, the top at z = 0.16 m (1 to 1.5 mm off).
# Its force (F_box_*, the fluid's on its particles) is in series.csv too.
# Time origin: t = 0 is the release, all at once (the door was pulled up in a few
# hundredths of a second).
# Gauges: H1..H4 at x = 0.496, 0.992, 1.488 and 2.638 m on the tank's centre line
# (y = 0.5 m; the document gives no lateral position, H1 stands behind the box), feet on
# the floor. Pressure sensors: P1..P4 on the box's upstream face at z = 0.021, 0.061,
# 0.101, 0.141 m; P5..P8 on its top at 0.021, 0.061, 0.101, 0.141 m from the upstream
# edge; all on the box's centre line y = 0.5 m (the document's lateral 0.176 m is not
# placed). As configs/lobovsky_h300.yaml, the probes sit h = 0.026 m off the face (x =
# 0.8505 m; z = 0.186 m on the top), centred on the first fluid layer as a flush sensor
# sees it (with DBC the fluid stands about h off the wall particles' surface).
# Scheme: the recommended one of docs/validation.md (Wendland, h = 1.3 dx, Tait,
# c0 = 20 sqrt(g H), artificial viscosity 0.02, Fourtakas diffusion 0.1, DBC, log-law
# wall friction, Verlet).
# docs/validation.md ("SPHERIC test 2") gives the comparison, the particle count and the
# run time.
schema_version: 1
name: spheric_test2
dimension: 3
dx: 0.02
h_over_dx: 1.3
lattice: cubic
fluid:
  rho0: 1000
  c0_coefficient: 20
gravity: [0, 0, -9.81]
geometry:
  tank:
    min: [-0.01, -0.01, -0.01]
    max: [3.23, 1.01, 1.0]
    layers: 2
  fluid_blocks:
    - min: [2.01, 0.01, 0.01]
      max: [3.21, 0.99, 0.53]
  solids:
    - name: box
      shape: box
      min: [0.6745, 0.31, 0.01]
      max: [0.8145, 0.69, 0.15]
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
end_time: 2.0
output:
  interval: 0.1
  frame_times: [0.4, 1.0]
  # 0.1 ms, about every step: the 5 ms pressure average of docs/validation.md then averages
  # the probes' signal itself, not 1 kHz samples of it (the model's acoustic noise has
  # periods down to about 2h/c0 = 1 ms; 1 ms samples gave P1 a 44.5 kPa peak, 0.1 ms 44.9).
  series_interval: 0.0001
  fields: [velocity, pressure, density, kind]
measurements:
  front_band: 0.02
  gauges:
    - {name: H1, position: [0.496, 0.5, 0.0]}
    - {name: H2, position: [0.992, 0.5, 0.0]}
    - {name: H3, position: [1.488, 0.5, 0.0]}
    - {name: H4, position: [2.638, 0.5, 0.0]}
  probes:
    - {name: P1, position: [0.8505, 0.5, 0.021]}
    - {name: P2, position: [0.8505, 0.5, 0.061]}
    - {name: P3, position: [0.8505, 0.5, 0.101]}
    - {name: P4, position: [0.8505, 0.5, 0.141]}
    - {name: P5, position: [0.8035, 0.5, 0.186]}
    - {name: P6, position: [0.7635, 0.5, 0.186]}
    - {name: P7, position: [0.7235, 0.5, 0.186]}
    - {name: P8, position: [0.6835, 0.5, 0.186]}
