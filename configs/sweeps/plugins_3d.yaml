# Every plugin in 3D (issue 10; tests/CMakeLists.txt: test_plugins_3d, `sph sweep --check`):
# every plugin of every slot, one at a time, on the small 3D dam break (the others at the
# base scene's choices, what the option needs of other slots from the registry, required
# parameters below). Generated over the registry: a new plugin joins at once.
# Each run must complete with no particle out, and its front error against Martin &
# Moyce's 2:1 column must stay within the committed value (plugins_3d.expected.csv,
# `sph sweep --write-expected`) plus the tolerance below: a plugin whose 3D terms were
# wrong would leak, blow up or move the front.
# Base: configs/dambreak_3d_small.yaml (a 2:1 column, a = 0.2 m wide from the back wall's
# surface at x = 0.01 m to the column's side, 0.4 m high, 0.18 m across; dx = 0.02 m,
# 1,800 fluid particles) to t = 0.25 s, T = t sqrt(2g/a) = 2.5: the front has run about
# 2.4 a. The check is against this file's committed errors, not the data: at this coarse
# lattice (a/10) the errors say little about accuracy. Measured (2026-12-17): most plugins
# 6-7% (Wendland, DBC, artificial viscosity); laminar and no viscosity 10%; the Riemann
# solvers 19% behind (their dissipation scales with h: in 2D at a/10 too their front
# is 18% behind DBC's at 0.25 s); repulsive_monaghan_kos 45% ahead: its wall row, dx from
# the fluid, pushes with about 15 g at t = 0 (R(q = 0.38) = A), a jolt that in 2D at a/10
# gives 0.49 m/s at 5 ms and in 3D, where the side walls push too, 0.94 m/s.
sweep_version: 1
name: plugins_3d
base: ../dambreak_3d_small.yaml
set:
  - end_time=0.25
  - output.frames=false
  - output.checkpoint_interval=0
  - output.series_interval=0.005
plugin_parameters:
  time_step.fixed: "{type: fixed, dt: 1.0e-4}"
  eos.ideal_gas: "{type: ideal_gas, gauge: true}"
expect: {outcome: completed, max_particles_out: 0}
groups:
  - name: plugin
    each_plugin: all
metrics:
  front:
    data: ../reference/martin_moyce_1952_2to1.csv
    t_column: T
    value_column: Z
    time_scale: 9.9045  # 1/s: T = t sqrt(2 g / a), a = 0.2 m
    length: 0.2         # m: x = Z a
    origin: 0.01        # m: the back wall's surface
    series_column: front_joined
expected_errors: plugins_3d.expected.csv
# A run fails the check if its front error exceeds the committed one by more than 10% of it
# plus 1 percentage point (as configs/sweeps/ci_matrix.yaml).
tolerance: {relative: 0.1, absolute: 1.0}
