# The thesis' comparison on its box (case 1, configs/dambreak_box.yaml as 2D-SPHysics'
# Case1, dx = 0.03 m, 4,290 fluid particles) to t = 3.1 s: the Shepard against the MLS
# density filter, every 30 steps, x artificial viscosity alpha from 0 (none) to the
# thesis' 0.3.
# Front error: the box is a 2:1 column (a = 1.0 - 0.015 = 0.985 m from the left wall's
# surface, its inner row at x = 0.015 m), compared with Martin & Moyce's 2:1 column to
# T = 3.2 (t = 0.72 s). Pressure noise (the thesis' reason for MLS): the rms spread of the
# pressure 0.1 m above the floor under the column (x = 0.3 m) around its 10 ms centred
# mean, over the whole run.
sweep_version: 1
name: thesis_box
base: ../dambreak_box.yaml
set:
  - end_time=3.1
  - output.frames=false
  - output.checkpoint_interval=0.5
  - "measurements.probes=[{name: floor, position: [0.3, 0.1]}]"
axes:
  physics.density_filter.type: [shepard, mls]
  physics.viscosity.alpha: [0, 0.05, 0.1, 0.2, 0.3]
metrics:
  front:
    data: ../reference/martin_moyce_1952_2to1.csv
    time_scale: 4.4630  # 1/s: T = t sqrt(2 g / a), a = 0.985 m
    length: 0.985       # m
    origin: 0.015       # m: the left wall's surface
  probe: floor
  noise_window: 0.01
charts:
  maps:
    - {x: physics.viscosity.alpha, y: physics.density_filter.type}
