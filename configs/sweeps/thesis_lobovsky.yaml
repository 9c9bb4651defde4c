# The thesis' comparison on its tank 2 (Lobovsky et al. 2014, H = 300 mm,
# configs/lobovsky_h300.yaml) at dx = H/50 = 6 mm (5,000 fluid particles; the validation
# runs H/100) to t = 0.7 s: the Shepard against the MLS density filter every 30 steps, in
# place of the scene's density diffusion, x artificial viscosity alpha; and the scene's own
# scheme (Fourtakas diffusion) at the same alphas.
# Pressure error: the probe at sensor 2 (15 mm above the floor, h = 7.8 mm off the
# downstream wall's surface, as the scene places its probes at H/100) averaged over 1 ms,
# against the experiment's median (../shared/reference, not in the repository: this sweep
# needs ../shared beside the checkout), rms over the first impact 2 <= t sqrt(g/H) <= 3.5
# (0.35 to 0.61 s), in percent of the median's peak. Noise: the probe's rms spread around
# its 10 ms centred mean over the same window.
sweep_version: 1
name: thesis_lobovsky
base: ../lobovsky_h300.yaml
set:
  - dx=0.006
  - geometry.tank.min=[-0.003, -0.003]
  - geometry.tank.max=[1.613, 0.6]
  - geometry.fluid_blocks[0].min=[0.003, 0.003]
  - geometry.fluid_blocks[0].max=[0.597, 0.297]
  - "measurements.probes=[{name: sensor2, position: [1.6022, 0.015]}]"
  - end_time=0.7
  - output.frames=false
groups:
  - name: filter
    set: ["physics.density_diffusion={type: none}"]
    axes:
      physics.density_filter.type: [shepard, mls]
      physics.viscosity.alpha: [0, 0.02, 0.05, 0.1, 0.3]
  - name: diffusion
    axes:
      physics.viscosity.alpha: [0, 0.02, 0.05, 0.1, 0.3]
metrics:
  pressure:
    data: ../../../shared/reference/lobovsky_2014_H300_sensor2_percentiles.csv
    t_column: tstar
    value_column: median
    time_scale: 5.7184  # 1/s: t* = t sqrt(g/H), H = 0.3 m
    scale: 2943         # Pa per unit: rho g H
    filter: 0.001       # s
  probe: sensor2
  noise_window: 0.01
  t_min: 0.35
  t_max: 0.612
charts:
  error: pressure
