# Lobovsky et al. (2014), H = 300 mm, released as the experiment released it: by lifting
# a gate (issue 9). Everything as configs/lobovsky_h300.yaml (which says where the geometry,
# sensors and data come from) but for the gate, the time origin and the resolution: dx = 3 mm
# (H/100; probes h = 3.9 mm off the wall), against which docs/validation.md compares it with
# the instant release at the same dx.
# Gate: a plate two rows thick in front of the column (outer particle rows at x = 0.6015
# and 0.6045 m, so its surface is the column's face at x = 0.6 m), from the floor's surface
# to z = 0.35 m, rising at 1.5 m/s from t = 0 until it has risen 0.45 m (stop = 0.3 s).
# Lobovsky et al. lifted their gate fast enough to count as an instant release by the
# criterion of Lauber & Hager (1998): the gate clears the column in less than
# sqrt(2 H / g) = 0.247 s. The speed of their mechanism is not in ../shared/reference, so
# 1.5 m/s (clearing H in 0.2 s) is an assumption within that criterion; docs/validation.md
# also runs it at 0.75 m/s (--set geometry.solids[0].motion.velocity=[0,0.75]) to show how
# much the gate's speed matters, and compares both with the instant release.
# Time origin: t = 0 when the gate starts to rise (the experiment's origin, to within
# its trigger).
schema_version: 1
name: lobovsky_h300_gate
dimension: 2
dx: 0.003
h_over_dx: 1.3
lattice: cubic
fluid:
  rho0: 1000
  c0_coefficient: 20
gravity: [0, -9.81]
geometry:
  tank:
    min: [-0.0015, -0.0015]
    max: [1.6115, 0.6]
    layers: 2
  fluid_blocks:
    - min: [0.0015, 0.0015]
      max: [0.5985, 0.2985]
  solids:
    - name: gate
      shape: box
      min: [0.6015, 0.0015]
      max: [0.6045, 0.35]
      motion: {type: translate, velocity: [0, 1.5], start: 0, stop: 0.3}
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
    - {name: sensor1, position: [1.6061, 0.003]}
    - {name: sensor2, position: [1.6061, 0.015]}
    - {name: sensor3, position: [1.6061, 0.03]}
    - {name: sensor4, position: [1.6061, 0.08]}
  forces:
    - {name: downstream_wall, min: [1.605, 0.0], max: [1.62, 0.61]}
