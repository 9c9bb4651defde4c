# Martin & Moyce (1952), the 2:1 column: a water column of width a =health 2.25 in = 0.05715 m
# and height 2a collapses onto a dry horizontal runway against a back wall.
# Geometry (2D): wall surfaces at x = 0 (back wall) and z = 0 (floor); the runway ends
# at a far wall at x = 1.0 m (17.5 a), beyond the longest record (Z = 14 at T = 9.2,
# t = 0.50 s). Fluid fills [0, a] x# DualSPHysics 5.4's own25,035 steps for 1 s of flow (113.5 s on 2 threads of this machine).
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
    [0, 2a]: particles at the centres of dx cells,
# dx = a/40 = 1.42875 mm (3al column at the back wall.
# Data: ../shared/reference/ = x/a against
# T = t sqrt(2g/a)) and martin_moyce_1952_2to1_fig3_digitized.csv (figure 3, to Z = 14).
# Scheme: the recommended one of docs/validation.md (Wendland, h = 1.3 dx, Tait,
# c0 = 20 sqrt(g H), artificial viscosity 0.02, Fourtakas diffusion 0.1, DBC, Verlet).
schema_version: 1
name: martin_moyce_2to1
dimension: 2
dx: 0.00142875
h_over_dx: 1.3
lattice: cubic
fluid:
  rho0