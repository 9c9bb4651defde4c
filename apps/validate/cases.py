"""The validation runs: which scene, with which overrides, and the data each is compared with.

Geometry convention of the validation scenes (configs/*.yaml): wall surfaces at x = 0
(back wall) and z = 0 (floor); fluid particles at the centres of dx cells; the walls'
inner rows dx/2 outside the surfaces. column_sets() rewrites a scene's geometry for
another dx (the resolution study) with that same convention.
"""

G = 9.81  # m/s^2, as the scenes


def fmt_vec(values):
    return "[" + ",".join(f"{v:.10g}" for v in values) + "]"


def column_sets(dx, width, height, tank_length, tank_height):
    """--set overrides for a column width x height at the back wall of a tank_length tank, at dx."""
    half = 0.5 * dx
    return [
        f"dx={dx:.10g}",
        f"geometry.tank.min={fmt_vec([-half, -half])}",
        f"geometry.tank.max={fmt_vec([tank_length + half, tank_height])}",
        f"geometry.fluid_blocks[0].min={fmt_vec([half, half])}",
        f"geometry.fluid_blocks[0].max={fmt_vec([width - half, height - half])}",
    ]


class Run:
    def __init__(self, name, scene, sets=(), about=""):
        self.name, self.scene, self.sets, self.about = name, scene, list(sets), about


# The box case's variants: the thesis' times for the pressure fields, to t = 3.1 s.
BOX_TIMES = [0.49, 1.59, 3.09]
_box = ["end_time=3.1", "output.interval=1.0", "output.frame_times=[0.49,1.59,3.09]",
        "measurements.surface_times=[0.49,1.59,3.09]"]
# SPHysics' walls: density integrated every 15th step. They let fluid particles through
# (up to 20 at once in the Shepard run), which the health check would remove and, past
# 10, stop the run for: off here (-1), so that the leaked particles stay, as in SPHysics.
# Alone outside the walls such a particle loses its density (0.70 rho0 at t = 0.67 s
# in the alpha = 0 run), so the density bound is lifted too.
_w15 = ["physics.boundary.density_every=15", "health.max_through_walls=-1", "health.max_density_deviation=0.9"]
KO_L = 0.146  # m, Koshizuka & Oka's column width
FRONT_SCENES = ["martin_moyce_2to1", "martin_moyce_square", "koshizuka_oka"]
FRONT_ALPHAS = [0.1, 0.3]  # besides the scheme's 0.02; 0.3 is the thesis' box-case value
KO_RESOLUTIONS = [25, 50, 100]  # L / dx; 50 is the scene's

# Lobovsky: the scene's H/150 (the recommended resolution for the impact pressures), and
# H/100 and H/120 for the first impact's resolution study; H/100 is also the gate
# section's instant release (the gate scene is at H/100).
LOBOVSKY_H = 0.3  # m
LOBOVSKY_RESOLUTIONS = [100, 120, 150]  # H / dx
LOBOVSKY_SCENE_RESOLUTION = 150  # configs/lobovsky_h300.yaml's own


def lobovsky_run(n):
    """The run of configs/lobovsky_h300.yaml at H/dx = n."""
    return "lobovsky_h300" if n == LOBOVSKY_SCENE_RESOLUTION else f"lobovsky_h300_dx{n}"


GATE_RUNS = [lobovsky_run(100), "lobovsky_h300_gate", "lobovsky_h300_gate_slow"]  # --section gate
SPHERIC_2D_DX = [0.02, 0.01, 0.005]  # m: the 2D section's resolution study (0.02 m: the 3D case's dx)


def spheric_2d_sets(dx):
    """--set overrides for configs/spheric_test2_2d.yaml at dx: its geometry's convention
    (wall surfaces at x = 0, 3.22 m and z = 0, inner rows dx/2 outside) and the probe h off
    the box's upstream face (x = 0.8245 m)."""
    half = 0.5 * dx
    return [
        f"dx={dx:.10g}",
        f"geometry.tank.min={fmt_vec([-half, -half])}",
        f"geometry.tank.max={fmt_vec([3.22 + half, 1.0])}",
        f"geometry.fluid_blocks[0].min={fmt_vec([2.0 + half, half])}",
        f"geometry.fluid_blocks[0].max={fmt_vec([3.22 - half, 0.54 - half])}",
        f"geometry.solids[0].min={fmt_vec([0.6645 + half, half])}",
        f"geometry.solids[0].max={fmt_vec([0.8245 - half, 0.16 - half])}",
        f"measurements.probes[0].position={fmt_vec([0.8245 + 1.3 * dx, 0.021])}",
    ]


def lobovsky_sets(dx):
    """--set overrides for configs/lobovsky_h300.yaml at dx: the column and tank by
    column_sets() and the four probes h = 1.3 dx off the downstream wall (x = 1.61 m)."""
    probes = [f"measurements.probes[{k}].position={fmt_vec([1.61 - 1.3 * dx, z])}"
              for k, z in enumerate((0.003, 0.015, 0.03, 0.08))]
    return column_sets(dx, 0.6, LOBOVSKY_H, 1.61, 0.6) + probes


def spheric_cells(length, dx):
    """The whole number of dx cells nearest to `length` (m)."""
    return int(length / dx + 0.5)


def spheric_3d_sets(dx):
    """--set overrides for configs/spheric_test2.yaml at a dx that divides the tank's length
    (3.22 m) and the box's length and height (0.161 m): the scene's geometry convention
    (wall surfaces at x = 0, 3.22 m, y = 0, z = 0, inner rows dx/2 outside; the width, the
    reservoir's length and depth and the box's width the nearest whole numbers of dx; the
    box's upstream face at x = 0.8245 m, centred across the tank), gauges and probes on the
    centre line, the probes h = 1.3 dx off the box. Written in full (repr): the generator puts
    wall rows on the lattice to 1e-9 dx."""
    def cells(length):
        return spheric_cells(length, dx)

    def vec(values):
        return "[" + ",".join(repr(float(v)) for v in values) + "]"

    half, width = 0.5 * dx, cells(1.0) * dx
    lx, lz, bx, by = cells(1.228) * dx, cells(0.55) * dx, cells(0.161) * dx, cells(0.403) * dx
    mid = 0.5 * width
    sets = [
        f"dx={dx!r}",
        f"geometry.tank.min={vec([-half, -half, -half])}",
        f"geometry.tank.max={vec([3.22 + half, width + half, 1.0])}",
        f"geometry.fluid_blocks[0].min={vec([3.22 - lx + half, half, half])}",
        f"geometry.fluid_blocks[0].max={vec([3.22 - half, width - half, lz - half])}",
        f"geometry.solids[0].min={vec([0.8245 - bx + half, mid - 0.5 * by + half, half])}",
        f"geometry.solids[0].max={vec([0.8245 - half, mid + 0.5 * by - half, bx - half])}",
    ]
    sets += [f"measurements.gauges[{k}].position={vec([x, mid, 0.0])}"
             for k, x in enumerate((0.496, 0.992, 1.488, 2.638))]
    sets += [f"measurements.probes[{k}].position={vec([0.8245 + 1.3 * dx, mid, z])}"
             for k, z in enumerate((0.021, 0.061, 0.101, 0.141))]
    sets += [f"measurements.probes[{k + 4}].position={vec([0.8245 - a, mid, bx + 1.3 * dx])}"
             for k, a in enumerate((0.021, 0.061, 0.101, 0.141))]
    return sets


# m: the two finest such dx, 3.22 m / 180 and / 200 (about 19 and 29 min); at / 200 the box's
# width (25 rows) and nearly the measured depth (34 layers) fit too.
SPHERIC_3D_FINE_DX = [3.22 / 180, 3.22 / 200]


def spheric_3d_run(dx):
    """The run of configs/spheric_test2.yaml at a dx of SPHERIC_3D_FINE_DX."""
    return f"spheric_test2_dx{dx * 1000:.1f}mm"


# What else might move the 2D section's front, at dx = 10 mm: (name, overrides, label).
SPHERIC_2D_VARIANTS = [
    ("mdbc", ["physics.boundary=mdbc"], "mDBC walls"),
    ("alpha0", ["physics.viscosity.alpha=0"], "no artificial viscosity"),
    ("c40", ["fluid.c0_coefficient=40"], "c0 = 40 sqrt(g H)"),
    ("gate", ["geometry.solids=[{name: box, shape: box, min: [0.6695, 0.005], max: [0.8195, 0.155]}, "
              "{name: gate, shape: box, min: [1.985, 0.005], max: [1.995, 0.6], "
              "motion: {type: translate, velocity: [0, 1.5], stop: 0.5}}]"], "a gate lifted at 1.5 m/s"),
]
# The wall model against the reservoir's drain (H4): the 3D case and the 2D section at its
# dx = 0.02 m to 2 s with mDBC walls, whose fluid stands dx/2 off a wall where DBC's stands
# further off it in the flow.
SPHERIC_MDBC_RUNS = ["spheric_test2_mdbc", "spheric_test2_2d_dx20mm_mdbc"]
SPHERIC_RUNS = (["spheric_test2"] + [spheric_3d_run(dx) for dx in SPHERIC_3D_FINE_DX] + [f"spheric_test2_2d_dx{dx * 1000:g}mm" for dx in SPHERIC_2D_DX]
                + [f"spheric_test2_2d_{v}" for v, _, _ in SPHERIC_2D_VARIANTS]
                + SPHERIC_MDBC_RUNS
                + ["martin_moyce_2to1", "martin_moyce_square", "koshizuka_oka"])  # --section spheric (the time origin's fronts)

RUNS = [
    Run("martin_moyce_2to1", "configs/martin_moyce_2to1.yaml", about="M&M 2:1, a/dx = 40"),
    Run("martin_moyce_square", "configs/martin_moyce_square.yaml", about="M&M square, a/dx = 40"),
    Run("koshizuka_oka", "configs/koshizuka_oka.yaml", about="K&O, L/dx = 50"),
] + [
    Run(f"koshizuka_oka_L{n}", "configs/koshizuka_oka.yaml", column_sets(KO_L / n, KO_L, 2 * KO_L, 4 * KO_L, 0.4),
        about=f"K&O, L/dx = {n} (resolution study)")
    for n in KO_RESOLUTIONS if n != 50
] + [
    # The fronts' sensitivity to the artificial viscosity (docs/validation.md, fronts): the
    # same scenes with alpha raised from the scheme's 0.02.
    Run(f"{scene}_alpha{a:g}", f"configs/{scene}.yaml", [f"physics.viscosity.alpha={a:g}"],
        about=f"{scene} with alpha = {a:g} (the fronts' sensitivity)")
    for scene in FRONT_SCENES for a in FRONT_ALPHAS
] + [
    # The fronts without the floor's turbulent friction (plugins/friction, log_law), which the scheme has.
    Run(f"{scene}_no_friction", f"configs/{scene}.yaml", ["physics.wall_friction=none"],
        about=f"{scene} without the wall friction (the fronts' sensitivity)")
    for scene in FRONT_SCENES
] + [
    # The fronts over mDBC's floor instead of DBC's, whose gap grows under moving water
    # (docs/validation.md, SPHERIC test 2).
    Run(f"{scene}_mdbc", f"configs/{scene}.yaml", ["physics.boundary=mdbc"],
        about=f"{scene} with mDBC walls (the fronts' sensitivity)")
    for scene in FRONT_SCENES
] + [
    Run(f"cruchaga_g{g}_a{a}", f"configs/cruchaga_g{g}.yaml", [f"physics.viscosity.alpha={a / 10:g}"],
        about=f"thesis tank 1, geometry {g}, alpha = {a / 10:g}")
    for g in (1, 2) for a in (2, 3)
] + [
    Run("lobovsky_h300", "configs/lobovsky_h300.yaml", about="Lobovsky H = 300 mm, H/dx = 150"),
] + [
    Run(lobovsky_run(n), "configs/lobovsky_h300.yaml", lobovsky_sets(LOBOVSKY_H / n),
        about=f"the same at H/dx = {n} (resolution" + ("; the gate section's instant release)" if n == 100 else ")"))
    for n in LOBOVSKY_RESOLUTIONS if n != LOBOVSKY_SCENE_RESOLUTION
] + [
    Run("lobovsky_h300_a01", "configs/lobovsky_h300.yaml",
        ["physics.viscosity.alpha=0.1", "end_time=0.45", "output.series_interval=0.001"],
        about="the same with the thesis' alpha = 0.1 (table 6.4)"),
    # The same tank released by a gate (issue 9), at the scene's 1.5 m/s and at half that.
    Run("lobovsky_h300_gate", "configs/lobovsky_h300_gate.yaml", about="Lobovsky H = 300 mm, gate lifted at 1.5 m/s"),
    Run("lobovsky_h300_gate_slow", "configs/lobovsky_h300_gate.yaml",
        ["geometry.solids[0].motion.velocity=[0,0.75]", "geometry.solids[0].motion.stop=0.6"],
        about="Lobovsky H = 300 mm, gate lifted at 0.75 m/s"),
    # SPHERIC test 2, the 3D dam break against a box (issue 10), at the scene's dx = 0.02 m and finer.
    Run("spheric_test2", "configs/spheric_test2.yaml", about="SPHERIC test 2 (3D), dx = 0.02 m"),
] + [
    Run(spheric_3d_run(dx), "configs/spheric_test2.yaml", spheric_3d_sets(dx),
        about=f"SPHERIC test 2 (3D), dx = {dx:.4f} m (3.22 m / {3.22 / dx:.0f})")
    for dx in SPHERIC_3D_FINE_DX
] + [
    Run("spheric_test2_mdbc", "configs/spheric_test2.yaml", ["physics.boundary=mdbc"],
        about="SPHERIC test 2 (3D), dx = 0.02 m, mDBC walls"),
    Run("spheric_test2_2d_dx20mm_mdbc", "configs/spheric_test2_2d.yaml", spheric_2d_sets(0.02) + ["physics.boundary=mdbc"],
        about="SPHERIC test 2's section (2D), dx = 20 mm, mDBC walls"),
] + [
    Run(f"spheric_test2_2d_dx{dx * 1000:g}mm", "configs/spheric_test2_2d.yaml", spheric_2d_sets(dx),
        about=f"SPHERIC test 2's centre-line section (2D), dx = {dx * 1000:g} mm")
    for dx in SPHERIC_2D_DX
] + [
    Run(f"spheric_test2_2d_{v}", "configs/spheric_test2_2d.yaml", spheric_2d_sets(0.01) + sets + ["end_time=0.6"],
        about=f"SPHERIC test 2's section (2D), dx = 10 mm, {label}")
    for v, sets, label in SPHERIC_2D_VARIANTS
] + [
    Run("box_mls", "configs/dambreak_box.yaml", _box, about="thesis case 1: MLS every 30 steps, alpha = 0.3"),
    Run("box_shepard", "configs/dambreak_box.yaml", _box + ["physics.density_filter.type=shepard"],
        about="thesis case 1: Shepard every 30 steps, alpha = 0.3"),
    # Without viscosity a particle by the left wall falls to 0.69 rho0 at t = 2.25 s, past
    # the default density bound (0.3), which stops the run: lifted to reach the thesis' 3.09 s.
    Run("box_mls_a0", "configs/dambreak_box.yaml",
        _box + ["physics.viscosity.alpha=0", "health.max_density_deviation=0.5"],
        about="thesis case 1: MLS, alpha = 0 (no viscosity)"),
    # As SPHysics: wall density integrated every 15th step only (_w15).
    Run("box_mls_w15", "configs/dambreak_box.yaml", _box + _w15,
        about="thesis case 1: MLS, alpha = 0.3, wall density every 15 steps (SPHysics)"),
    Run("box_shepard_w15", "configs/dambreak_box.yaml",
        _box + ["physics.density_filter.type=shepard"] + _w15,
        about="thesis case 1: Shepard, alpha = 0.3, wall density every 15 steps (SPHysics)"),
    Run("box_mls_a0_w15", "configs/dambreak_box.yaml",
        _box + ["physics.viscosity.alpha=0"] + _w15,
        about="thesis case 1: MLS, alpha = 0, wall density every 15 steps (SPHysics)"),
]

# Front data sets: (run, reference file, length scale a (m), time scale T/t (1/s), label, T's definition).
FRONT_DATA = [
    ("martin_moyce_2to1", "martin_moyce_1952_2to1.csv", 0.05715, (2 * G / 0.05715) ** 0.5,
     "Martin & Moyce 2:1, table 2", "T = t sqrt(2g/a)"),
    ("martin_moyce_2to1", "martin_moyce_1952_2to1_fig3_digitized.csv", 0.05715, (2 * G / 0.05715) ** 0.5,
     "Martin & Moyce 2:1, figure 3 (a = 2.25 in)", "T = t sqrt(2g/a)"),
    ("martin_moyce_square", "martin_moyce_1952_square.csv", 0.05715, (G / 0.05715) ** 0.5,
     "Martin & Moyce square", "T = t sqrt(g/a)"),
    ("koshizuka_oka", "koshizuka_oka_1996_front.csv", KO_L, (2 * G / KO_L) ** 0.5, "Koshizuka & Oka",
     "T = t sqrt(2g/L)"),
]
