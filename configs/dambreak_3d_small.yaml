# A small 3D dam break, the smoke test of the 3D path: a 0.2 m x 0.2 m x 0.4 m water
# column in the corner of a 0.8 m x 0.2 m x 0.5 m open tank (dynamic boundaries, two
# rows), cubic lattice with dx = 0.02 m. Time origin: release at t = 0. No reference
# data; the 3D validation case (SPHERIC test 2) belongs to the 3D issue.
schema_version: 1
name: dambreak_3d_small
dimension: 3
dx: 0.02
h_over_dx: 1.3
lattice: cubic
fluid:
  rho0: 1000
  c0_coefficient: 10
geometry:
  tank:
    min: [0.0, 0.0, 0.0]
    max: [0.8, 0.2, 0.5]
    layers: 2
  fluid_blocks:
    - min: [0.02, 0.02, 0.02]
      max: [0.2, 0.18, 0.4]
physics:
  kernel: wendland
  eos: tait
  viscosity: {type: artificial, alpha: 0.1}
  density_filter: {type: mls, every: 30}
  boundary: dbc
  xsph: {type: monaghan, eps: 0.5}
end_time: 0.4
output:
  interval: 0.05
