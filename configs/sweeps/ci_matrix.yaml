# The correction matrix .ci/run runs (tests/CMakeLists.txt: test_ci_matrix, `sph sweep
# --check`): every plugin of every slot on the coarse box dam break, one at a time on the
# default base (the others at their defaults, what the option needs of other slots from
# the registry, required parameters below), then every density filter or diffusion term
# x every viscosity x every wall model. Generated over the registry: a new plugin joins
# the matrix at once.
# Each run must complete with no particle out (none lost through a wall or out of the
# domain), and its front error against Martin & Moyce's 2:1 column must stay within the
# committed value (ci_matrix.expected.csv, `sph sweep --write-expected`) plus the
# tolerance below.
# Base: configs/dambreak_box.yaml at dx = 0.04 m (about 2,300 fluid particles; the fluid
# one dx from the inner wall rows, as in the full case) to t = 0.4 s: 400 to 900 steps.
# At dx = 0.06 m only two particle rows lie in the front's band and the quadratic and
# Gaussian kernels' toe rides above it (front 27% behind at 0.4 s); at 0.04 m every
# kernel's front agrees with Wendland's within 0.5% (measured).
# The box is a 2:1 column: width a = 1.0 - 0.02 = 0.98 m from the left wall's inner row
# (x = 0.02 m, the wall surface of this scene) to the column's right side, height 2a.
sweep_version: 1
name: ci_matrix
base: ../dambreak_box.yaml
set:
  - dx=0.04
  - geometry.tank.min=[0.02, 0.02]
  - geometry.tank.max=[3.98, 4.0]
  - geometry.fluid_blocks[0].min=[0.06, 0.06]
  - end_time=0.4
  - output.frames=false
  - output.checkpoint_interval=0
# Plugin parameters without a default; ideal_gas: gauge pressure, so that the dam break
# starts at p = 0 on its free surface.
plugin_parameters:
  time_step.fixed: "{type: fixed, dt: 1.0e-4}"
  eos.ideal_gas: "{type: ideal_gas, gauge: true}"
expect: {outcome: completed, max_particles_out: 0}
groups:
  - name: plugin
    each_plugin: all
  # The crossed groups run on walls four bcc rows deep (2 dx, 0.08 m; the default is two,
  # dx/2 deep), a base every wall model holds: mdbc's wall particles take the fluid's own
  # density, so at the thin, fast front (p near 0) only viscosity resists a particle
  # approaching them, and through two rows it leaks: with no, laminar or laminar + SPS
  # viscosity 11 or 12 particles pass the floor's inner row by 0.14 to 0.39 s (the health
  # bound is 10), with artificial viscosity and Molteni's or Fourtakas' diffusion 9 to 11;
  # three rows hold (measured, docs/sweeps.md). The one-at-a-time group above keeps the
  # default walls.
  - name: filter_x_viscosity_x_walls
    set: [geometry.tank.layers=4]
    axes:
      physics.density_filter: ["*"]
      physics.viscosity: ["*"]
      physics.boundary: ["*"]
  - name: diffusion_x_viscosity_x_walls
    set: ["physics.density_filter={type: none}", geometry.tank.layers=4]
    axes:
      physics.density_diffusion: ["*"]
      physics.viscosity: ["*"]
      physics.boundary: ["*"]
# Known failures (measured; docs/sweeps.md): on the four-row walls mdbc still fails with
# neither a density filter nor a diffusion term and no artificial viscosity: the density
# leaves the bound at 0.35 s with no or laminar viscosity (3 particles out by then), and with
# laminar + SPS 10 particles pass the floor, at the bound. Nothing but the walls' pressure
# holds the raw continuity density there; DualSPHysics runs mdbc with density diffusion.
# A run near a bound may land on either side of it on another CPU: every such outcome is
# accepted for these six runs, and the table shows which.
expect_where:
  - where: {physics.boundary: mdbc, physics.density_filter: none, physics.viscosity: [none, laminar, laminar_sps]}
    expect: "failed:density_bound|failed:through_walls|completed"
  - where: {physics.boundary: mdbc, physics.density_diffusion: none, physics.viscosity: [none, laminar, laminar_sps]}
    expect: "failed:density_bound|failed:through_walls|completed"
metrics:
  front:
    data: ../reference/martin_moyce_1952_2to1.csv
    t_column: T
    value_column: Z
    time_scale: 4.4744  # 1/s: T = t sqrt(2 g / a), a = 0.98 m
    length: 0.98        # m: x = Z a
    origin: 0.02        # m: the left wall surface
    series_column: front_joined
expected_errors: ci_matrix.expected.csv
# A run fails the check if its front error exceeds the committed one by more than 10%
# of it plus 1 percentage point (compilers and CPUs round differently; a real change of
# the physics moves it by more).
tolerance: {relative: 0.1, absolute: 1.0}
