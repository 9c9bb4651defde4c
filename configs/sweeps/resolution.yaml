# Resolution against accuracy and cost: Koshizuka & Oka's collapse (configs/koshizuka_oka.yaml,
# the recommended scheme) from L/dx = 20 to 100, with Fourtakas density diffusion (the
# scene's), or instead a Shepard or MLS density filter every 30 steps, to t = 0.3 s.
# Geometry per resolution as apps/validate/cases.py column_sets: wall surfaces at x = 0 and
# z = 0, fluid particles at the centres of dx cells, the walls' inner rows dx/2 outside.
# Front error: against Koshizuka & Oka's data to T = 3.1 (t = 0.27 s).
sweep_version: 1
name: resolution
base: ../koshizuka_oka.yaml
set: [output.frames=false]
groups:
  - name: fourtakas
    combinations:
      - {name: "L20", dx: 0.0073, geometry.tank.min: "[-0.00365, -0.00365]", geometry.tank.max: "[0.58765, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.00365, 0.00365]", "geometry.fluid_blocks[0].max": "[0.14235, 0.28835]"}
      - {name: "L30", dx: 0.004866666667, geometry.tank.min: "[-0.002433333333, -0.002433333333]", geometry.tank.max: "[0.5864333333, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.002433333333, 0.002433333333]", "geometry.fluid_blocks[0].max": "[0.1435666667, 0.2895666667]"}
      - {name: "L40", dx: 0.00365, geometry.tank.min: "[-0.001825, -0.001825]", geometry.tank.max: "[0.585825, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.001825, 0.001825]", "geometry.fluid_blocks[0].max": "[0.144175, 0.290175]"}
      - {name: "L50", dx: 0.00292, geometry.tank.min: "[-0.00146, -0.00146]", geometry.tank.max: "[0.58546, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.00146, 0.00146]", "geometry.fluid_blocks[0].max": "[0.14454, 0.29054]"}
      - {name: "L70", dx: 0.002085714286, geometry.tank.min: "[-0.001042857143, -0.001042857143]", geometry.tank.max: "[0.5850428571, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.001042857143, 0.001042857143]", "geometry.fluid_blocks[0].max": "[0.1449571429, 0.2909571429]"}
      - {name: "L100", dx: 0.00146, geometry.tank.min: "[-0.00073, -0.00073]", geometry.tank.max: "[0.58473, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.00073, 0.00073]", "geometry.fluid_blocks[0].max": "[0.14527, 0.29127]"}
  - name: shepard
    set: ["physics.density_diffusion={type: none}", "physics.density_filter={type: shepard, every: 30}"]
    combinations:
      - {name: "L20", dx: 0.0073, geometry.tank.min: "[-0.00365, -0.00365]", geometry.tank.max: "[0.58765, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.00365, 0.00365]", "geometry.fluid_blocks[0].max": "[0.14235, 0.28835]"}
      - {name: "L30", dx: 0.004866666667, geometry.tank.min: "[-0.002433333333, -0.002433333333]", geometry.tank.max: "[0.5864333333, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.002433333333, 0.002433333333]", "geometry.fluid_blocks[0].max": "[0.1435666667, 0.2895666667]"}
      - {name: "L40", dx: 0.00365, geometry.tank.min: "[-0.001825, -0.001825]", geometry.tank.max: "[0.585825, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.001825, 0.001825]", "geometry.fluid_blocks[0].max": "[0.144175, 0.290175]"}
      - {name: "L50", dx: 0.00292, geometry.tank.min: "[-0.00146, -0.00146]", geometry.tank.max: "[0.58546, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.00146, 0.00146]", "geometry.fluid_blocks[0].max": "[0.14454, 0.29054]"}
      - {name: "L70", dx: 0.002085714286, geometry.tank.min: "[-0.001042857143, -0.001042857143]", geometry.tank.max: "[0.5850428571, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.001042857143, 0.001042857143]", "geometry.fluid_blocks[0].max": "[0.1449571429, 0.2909571429]"}
      - {name: "L100", dx: 0.00146, geometry.tank.min: "[-0.00073, -0.00073]", geometry.tank.max: "[0.58473, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.00073, 0.00073]", "geometry.fluid_blocks[0].max": "[0.14527, 0.29127]"}
  - name: mls
    set: ["physics.density_diffusion={type: none}", "physics.density_filter={type: mls, every: 30}"]
    combinations:
      - {name: "L20", dx: 0.0073, geometry.tank.min: "[-0.00365, -0.00365]", geometry.tank.max: "[0.58765, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.00365, 0.00365]", "geometry.fluid_blocks[0].max": "[0.14235, 0.28835]"}
      - {name: "L30", dx: 0.004866666667, geometry.tank.min: "[-0.002433333333, -0.002433333333]", geometry.tank.max: "[0.5864333333, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.002433333333, 0.002433333333]", "geometry.fluid_blocks[0].max": "[0.1435666667, 0.2895666667]"}
      - {name: "L40", dx: 0.00365, geometry.tank.min: "[-0.001825, -0.001825]", geometry.tank.max: "[0.585825, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.001825, 0.001825]", "geometry.fluid_blocks[0].max": "[0.144175, 0.290175]"}
      - {name: "L50", dx: 0.00292, geometry.tank.min: "[-0.00146, -0.00146]", geometry.tank.max: "[0.58546, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.00146, 0.00146]", "geometry.fluid_blocks[0].max": "[0.14454, 0.29054]"}
      - {name: "L70", dx: 0.002085714286, geometry.tank.min: "[-0.001042857143, -0.001042857143]", geometry.tank.max: "[0.5850428571, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.001042857143, 0.001042857143]", "geometry.fluid_blocks[0].max": "[0.1449571429, 0.2909571429]"}
      - {name: "L100", dx: 0.00146, geometry.tank.min: "[-0.00073, -0.00073]", geometry.tank.max: "[0.58473, 0.4]",
         "geometry.fluid_blocks[0].min": "[0.00073, 0.00073]", "geometry.fluid_blocks[0].max": "[0.14527, 0.29127]"}
metrics:
  front:
    data: ../reference/koshizuka_oka_1996_front.csv
    time_scale: 11.5925  # 1/s: T = t sqrt(2 g / L), L = 0.146 m
    length: 0.146        # m: x = Z L from the back wall's surface (x = 0)
