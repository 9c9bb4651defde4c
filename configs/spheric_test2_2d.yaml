# SPHERIC test 2 (configs/spheric_test2.yaml) cut along the tank's centre line: the x-z
# section through the box, as a 2D scene, for a resolution study the 3D case cannot afford
# on 2 cores (docs/validation.md, SPHERIC test 2). Everything as the 3D scene (geometry,
# scheme, gauges H1-H4 and sensor P1 on the box's upstream face, h off it); in 2D the box
# is a wall across the whole width, so what the flow does behind it (H1) and its load
# differ from the 3D case: only the reservoir (H4), the run-up to the box (H2, H3) and the
# first impact on it compare.
# Geometry at dx = 0.02 m (apps/validate/cases.py rewrites it for finer dx with the same
# convention): wall surfaces at x = 0, 3.22 m and z = 0, inner wall rows dx/2 outside
# them; water x in [2.0, 3.22], z in [0, 0.54] m; box x in [0.6645, 0.8245], z in [0, 0.16] m.
schema_version: 1
name: spheric_test2_2d
dimension: 2
dx: 0.02
h_over_dx: 1.3
lattice: cubic
fluid:
  rho0: 1000
  c0_coefficient: 20
gravity: [0, -9.81]
geometry:
  tank:
    min: [-0.01, -0.01]
    max: [3.23, 1.0]
    layers: 2
  fluid_blocks:
    - min: [2.01, 0.01]
      max: [3.21, 0.53]
  solids:
    - name: box
      shape: box
      min: [0.6745, 0.01]
      max: [0.8145, 0.15]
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
  interval: 0.5
  # 0.1 ms, about every step: the 5 ms pressure average of docs/validation.md then averages
  # the probes' signal itself, not 1 kHz samples of it (the model's acoustic noise has
  # periods down to about 2h/c0 = 1 ms; in the 3D scene 1 ms samples gave P1 a 44.5 kPa
  # peak, 0.1 ms 44.9).
  series_interval: 0.0001
  fields: [velocity, pressure, density, kind]
measurements:
  gauges:
    - {name: H1, position: [0.496, 0.0]}
    - {name: H2, position: [0.992, 0.0]}
    - {name: H3, position: [1.488, 0.0]}
    - {name: H4, position: [2.638, 0.0]}
  probes:
    - {name: P1, position: [0.8505, 0.021]}
