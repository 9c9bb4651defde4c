#!/usr/bin/python3
"""Every scene in configs/ and every run apps/validate makes passes `sph check`, whose
tank check requires each wall row on its face to 1e-9 dx (core/scene: tank_row_problems):
the far wall of a tank whose extent is not a whole number of rows keeps all its rows.
Usage: test_scene_walls.py SPH_BINARY SOURCE_DIR"""
import glob
import os
import subprocess
import sys

sph, src = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(src, "apps", "validate"))
import cases  # noqa: E402  (the validation's runs: scene and --set overrides)

checks = [(os.path.relpath(f, src), f, []) for f in sorted(glob.glob(os.path.join(src, "configs", "**", "*.yaml"),
                                                                     recursive=True))
          if "/sweeps/" not in f and "/reference/" not in f]
checks += [(f"validate:{run.name}", os.path.join(src, run.scene), run.sets) for run in cases.RUNS]
failed = 0
for label, scene, sets in checks:
    cmd = [sph, "check", scene] + (["--set"] + sets if sets else [])
    done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    ok = done.returncode == 0 and "every row on their faces" in done.stdout
    if not ok:
        failed += 1
        print(f"FAIL {label} (exit {done.returncode}):\n" + "\n".join(done.stdout.splitlines()[-6:]))
    else:
        print(f"ok {label}")
print(f"{len(checks) - failed} passed, {failed} failed")
sys.exit(1 if failed else 0)
