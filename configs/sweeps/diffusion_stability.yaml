# Where density diffusion and the time integrators part ways, on the recommended scheme
# (configs/koshizuka_oka.yaml: Fourtakas diffusion, artificial viscosity 0.02, Verlet with
# an Euler step every 20; L/50, to t = 0.27 s, the data's record): Fourtakas' delta x
# Verlet's euler_every, delta x CFL at an Euler step every 20 (the recommended scheme's),
# and delta x every integrator (Verlet at its default, 40).
# Why Verlet: its v^{n+1} = v^{n-1} + 2 dt F^n, rho^{n+1} = rho^{n-1} + 2 dt D^n is a
# leapfrog step, which does not damp a diffusive term (density diffusion, viscosity) but
# lets its computational mode, the one that flips sign every step, grow at the rate the
# term should damp it; only the Euler step every euler_every steps holds that mode back.
# Results: docs/sweeps.md ("Density diffusion against the integrators").
sweep_version: 1
name: diffusion_stability
base: ../koshizuka_oka.yaml
set: [end_time=0.27, output.frames=false, output.checkpoint_interval=0]
groups:
  - name: delta_x_euler_every
    axes:
      physics.density_diffusion.delta: [0.05, 0.1, 0.15, 0.2, 0.3]
      integrator.euler_every: [10, 20, 40, 60]
  - name: delta_x_cfl
    set: [integrator.euler_every=20]  # the recommended scheme's interval
    axes:
      physics.density_diffusion.delta: [0.05, 0.1, 0.15, 0.2, 0.3]
      time_step.cfl: [0.1, 0.2, 0.3, 0.4]
  - name: delta_x_integrator
    axes:
      physics.density_diffusion.delta: [0.05, 0.1, 0.15, 0.2, 0.3]
      integrator: ["*"]
metrics:
  front:
    data: ../reference/koshizuka_oka_1996_front.csv
    time_scale: 11.593  # 1/s: T = t sqrt(2 g / L), L = 0.146 m
    length: 0.146       # m
    origin: 0           # m: the back wall's surface
charts:
  maps:
    - {group: delta_x_euler_every, x: physics.density_diffusion.delta, y: integrator.euler_every}
    - {group: delta_x_cfl, x: physics.density_diffusion.delta, y: time_step.cfl}
    - {group: delta_x_integrator, x: physics.density_diffusion.delta, y: integrator}
