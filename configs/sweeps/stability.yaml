# Where each method fails: the coarse box dam break (configs/dambreak_box.yaml at
# dx = 0.04 m, 2,350 fluid particles) to t = 1.5 s, through the collapse and the impact on
# the right wall (about 1.0 s), with settings known to fail among the sound ones:
#   alpha_x_cfl  artificial viscosity alpha (0 = none) x CFL number (0.8 and 1.0 too large
#                for the Monaghan & Kos step), per density filter
#   alpha_x_c0   alpha x speed of sound: c0 = 10 sqrt(g H) = 44.3 m/s is the scene's
#                (Mach 0.1 at the front's 4.4 m/s); 15 m/s is Mach 0.3
#   tension      the cubic spline kernel, whose tensile instability SPHysics corrects,
#                with and without Monaghan's correction, per alpha
# The outcome of a failed run is the health check that stopped it (docs/reliability.md):
# nan, density_bound (|rho/rho0 - 1| > 0.3), through_walls, out_of_domain, dt_collapse.
# Front error: against Martin & Moyce's 2:1 column (the box is one, a = 0.98 m); noise:
# the rms spread of the pressure at a probe 0.1 m above the floor under the column around
# its 10 ms centred mean.
sweep_version: 1
name: stability
base: ../dambreak_box.yaml
set:
  - dx=0.04
  - geometry.tank.min=[0.02, 0.02]
  - geometry.tank.max=[3.98, 4.0]
  - geometry.fluid_blocks[0].min=[0.06, 0.06]
  - end_time=1.5
  - output.frames=false
  - output.checkpoint_interval=0.5
  - "measurements.probes=[{name: floor, position: [0.3, 0.1]}]"
groups:
  - name: alpha_x_cfl
    axes:
      physics.density_filter: ["*"]
      physics.viscosity.alpha: [0, 0.01, 0.05, 0.1, 0.3]
      time_step.cfl: [0.1, 0.2, 0.4, 0.8, 1.0]
  - name: alpha_x_c0
    axes:
      physics.viscosity.alpha: [0, 0.01, 0.05, 0.1, 0.3]
      fluid.c0: [10, 15, 22, 30, 44.3]
  - name: tension
    set: [physics.kernel=cubic_spline]
    axes:
      physics.tensile_correction: ["*"]
      physics.viscosity.alpha: [0, 0.01, 0.05, 0.1, 0.3]
metrics:
  front:
    data: ../reference/martin_moyce_1952_2to1.csv
    time_scale: 4.4744  # 1/s: T = t sqrt(2 g / a), a = 0.98 m
    length: 0.98        # m
    origin: 0.02        # m: the left wall surface
  probe: floor
  noise_window: 0.01
charts:
  maps:
    - {group: alpha_x_cfl, x: physics.viscosity.alpha, y: time_step.cfl, panels: physics.density_filter}
    - {group: alpha_x_c0, x: physics.viscosity.alpha, y: fluid.c0}
    - {group: tension, x: physics.viscosity.alpha, y: physics.tensile_correction}
