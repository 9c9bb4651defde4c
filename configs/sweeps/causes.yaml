# The health checks through `sph sweep --check` (ctest test_causes): for each failure
# cause a short run that triggers it must end failed with that cause (not a crash, not a
# hang), and the same run with the cure must complete. The sweep's table gives each
# failure's cause and time; docs/reliability.md describes the checks.
sweep_version: 1
name: causes
set: [output.frames=false, output.checkpoint_interval=0]
groups:
  # A fixed time step 20 times the stable one on the still tank: the pressure waves
  # compress the fluid past |rho/rho0 - 1| = 0.3. Cure: the variable (CFL) step.
  - name: density_bound
    base: ../still_tank.yaml
    set: [end_time=0.1]
    combinations:
      - {name: trigger, time_step: "{type: fixed, dt: 0.005}", expect: "failed:density_bound"}
      - {name: cure, time_step: "{type: variable, cfl: 0.2}", expect: completed}
  # The same too-large step with the density bound lifted (to 1e300: nothing holds the
  # pressure back) and Tait's exponent 7.5: the density overshoots below zero, and a
  # negative density to a non-integer power is NaN. Cure: the variable step.
  - name: nan
    base: ../still_tank.yaml
    set: [end_time=0.3, health.max_density_deviation=1.0e300, "physics.eos={type: tait, gamma: 7.5}"]
    combinations:
      - {name: trigger, time_step: "{type: fixed, dt: 0.005}", expect: "failed:nan"}
      - {name: cure, time_step: "{type: variable, cfl: 0.2}", expect: completed}
  # The box's column launched upwards at 30 m/s leaves the domain (the tank's height and
  # half again) all at once. Cure: launched at 3 m/s it stays in.
  - name: out_of_domain
    base: ../dambreak_box.yaml
    set: [end_time=0.3, max_lost_per_step=10]
    combinations:
      - {name: trigger, "geometry.fluid_blocks[0].velocity": "[0, 30]", expect: "failed:out_of_domain"}
      - {name: cure, "geometry.fluid_blocks[0].velocity": "[0, 3]", expect: completed}
  # The box's column thrown at the floor at 100 m/s: the wall particles cannot stop it,
  # and fluid passes through the floor (density bound lifted so that the wall check is
  # the one that speaks). Cure: thrown at 2 m/s the floor holds it.
  - name: through_walls
    base: ../dambreak_box.yaml
    set: [end_time=0.1, health.max_through_walls=0, health.max_density_deviation=1.0e9]
    combinations:
      - {name: trigger, "geometry.fluid_blocks[0].velocity": "[0, -100]", expect: "failed:through_walls"}
      - {name: cure, "geometry.fluid_blocks[0].velocity": "[0, -2]", expect: completed}
  # The box's dt falls by about 3% in its first 0.2 s as the flow speeds up: a bound of
  # 0.99 of the first dt is broken. Cure: the default bound, 1e-3.
  - name: dt_collapse
    base: ../dambreak_box.yaml
    set: [end_time=0.2]
    combinations:
      - {name: trigger, health.min_dt_fraction: 0.99, expect: "failed:dt_collapse"}
      - {name: cure, health.min_dt_fraction: 1.0e-3, expect: completed}
