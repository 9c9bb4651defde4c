#!/usr/bin/python3
"""The charts of a sweep folder (`sph sweep` calls this; rerun it by hand the same way).

    /usr/bin/python3 apps/sweep/sweep_charts.py SWEEP_DIR

Reads SWEEP_DIR/sweep.json and sweep.csv; writes, beside them:
  accuracy_vs_cost.png/.csv  error against wall time, log axes, every completed run a
                             labelled point, the Pareto front (no run both cheaper and
                             more accurate) drawn through its points
  stability_map[_GROUP].png/.csv  per charts.maps entry: x x y, one panel per `panels`
                             value, each cell coloured by outcome (failure cause and time)
Debian's python3 with python3-numpy and python3-matplotlib.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

COLOURS = {
    "completed": "#4caf50",
    "nan": "#b71c1c",
    "density_bound": "#ef6c00",
    "through_walls": "#6a1b9a",
    "out_of_domain": "#1565c0",
    "dt_collapse": "#f9a825",
    "other": "#5d4037",
    "invalid": "#9e9e9e",
    "error": "#000000",
    "interrupted": "#ffffff",
}


def fnum(s):
    try:
        v = float(s)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None


def outcome_key(r):
    return r["cause"] or "other" if r["outcome"] == "failed" else r["outcome"]


SHORT = (("physics.", ""), ("viscosity.alpha", "alpha"), ("time_step.cfl", "cfl"), ("fluid.c0", "c0"),
         ("density_filter.type=", ""), ("density_filter=", ""), ("density_diffusion=", ""),
         ("tensile_correction=", "tensile "))


def shorten(label):
    for long, short in SHORT:
        label = label.replace(long, short)
    return label


def labels(rows):
    """Each run's label: the parts of its name (after the group, split at '+') that not every run shares."""
    parts = [r["name"][len(r["group"]) + 1:].split("+") if r["name"].startswith(r["group"] + "-") else [r["name"]]
             for r in rows]
    common = set.intersection(*[set(p) for p in parts]) if len(parts) > 1 else set()
    out = [shorten(", ".join(x for x in p if x not in common) or r["name"]) for p, r in zip(parts, rows)]
    if len({r["group"] for r in rows}) > 1:  # the group says what the run's values are applied to
        out = [f"{r['group']}: {lab}" for r, lab in zip(rows, out)]
    return out


def pareto(points):
    """Indices of the points no other point beats in both cost and error (x, y ascending)."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], math.inf
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def accuracy_chart(d, meta, rows):
    col = "front_error_pct" if meta["charts"]["error"] == "front" else "pressure_error_pct"
    done = [r for r in rows if r["outcome"] == "completed" and fnum(r[col]) and fnum(r["wall_s"])]
    if not done:
        print(f"sweep_charts: no completed run with {col}: no accuracy chart")
        return None
    lab = labels(done)
    pts = [(fnum(r["wall_s"]), fnum(r[col])) for r in done]
    front = pareto(pts)
    fig, ax = plt.subplots(figsize=(8, 5.5))
    groups = sorted({r["group"] for r in done})
    for gi, g in enumerate(groups):
        idx = [i for i, r in enumerate(done) if r["group"] == g]
        ax.plot([pts[i][0] for i in idx], [pts[i][1] for i in idx], "o", color=f"C{gi}", ms=5,
                label=g if len(groups) > 1 else None)
    # Every point labelled in a small sweep; in a large one the Pareto front's (the table has the rest).
    for i, (x, y) in enumerate(pts):
        if len(pts) <= 24 or i in front:
            ax.annotate(lab[i], (x, y), fontsize=6, xytext=(3, 3), textcoords="offset points")
    fx = [pts[i][0] for i in front]
    fy = [pts[i][1] for i in front]
    ax.step(fx, fy, where="post", color="k", lw=1, label="Pareto front")
    ax.plot(fx, fy, "o", mfc="none", mec="k", ms=9)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time (s)")
    what = "front" if col.startswith("front") else "pressure-probe"
    ax.set_ylabel(f"{what} error against the data, rms (%)")
    failed = [r for r in rows if r["outcome"] != "completed"]
    title = f"{meta['name']}: accuracy against cost" + ("" if len(pts) <= 24 else ", the Pareto front labelled")
    if failed:
        title += f" ({len(failed)} runs did not complete: stability map)"
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.savefig(os.path.join(d, "accuracy_vs_cost.png"), dpi=110, bbox_inches="tight")
    plt.close(fig)
    with open(os.path.join(d, "accuracy_vs_cost.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["name", "label", "wall_s", col, "pareto"])
        for i, r in enumerate(done):
            w.writerow([r["name"], lab[i], pts[i][0], pts[i][1], "yes" if i in front else ""])
    return "accuracy_vs_cost.png"


def stability_map(d, meta, rows, spec, stem):
    """One map: the runs of spec's group on the spec["x"] x spec["y"] grid, a panel per spec["panels"] value."""
    x, y, panels = spec["x"], spec["y"], spec["panels"]
    rows = [r for r in rows if r.get(x, "") and r.get(y, "") and (not spec["group"] or r["group"] == spec["group"])]
    if not rows:
        print(f"sweep_charts: no run chooses both {x} and {y}: no map {stem}")
        return None

    def ordered(key, rs):
        seen = []
        for r in rs:
            if r.get(key, "") not in seen:
                seen.append(r.get(key, ""))
        try:
            return sorted(seen, key=float)
        except ValueError:
            return seen

    pvals = ordered(panels, rows) if panels else [""]
    xs, ys = ordered(x, rows), ordered(y, rows)
    fig, axes = plt.subplots(1, len(pvals), figsize=(1.2 + 1.1 * len(xs) * len(pvals), 1.0 + 0.7 * len(ys)),
                             squeeze=False)
    used = set()
    out = []
    for ax, pv in zip(axes[0], pvals):
        for j, yv in enumerate(ys):
            for i, xv in enumerate(xs):
                cell = [r for r in rows if r.get(x) == xv and r.get(y) == yv and (not panels or r.get(panels) == pv)]
                if not cell:
                    continue
                ok = [r for r in cell if r["outcome"] == "completed"]
                bad = [r for r in cell if r["outcome"] != "completed"]
                key = outcome_key(bad[0]) if bad else "completed"
                used.add(key)
                ax.add_patch(plt.Rectangle((i - 0.5, j - 0.5), 1, 1, color=COLOURS.get(key, "#000000"), ec="w"))
                if bad:
                    t = fnum(bad[0]["t_end_s"])
                    txt = (key.replace("_", "\n") if key != "invalid" else "invalid") + (
                        f"\n{t:.2f} s" if t is not None and bad[0]["outcome"] == "failed" else "")
                else:
                    txt = "ok"
                if len(cell) > 1:
                    txt += f"\n{len(ok)}/{len(cell)} ok"
                ax.text(i, j, txt, ha="center", va="center", fontsize=6)
                for r in cell:
                    out.append([pv, xv, yv, r["name"], r["outcome"], r["cause"], r["t_end_s"]])
        ax.set_xlim(-0.5, len(xs) - 0.5)
        ax.set_ylim(-0.5, len(ys) - 0.5)
        ax.set_xticks(range(len(xs)))
        ax.set_xticklabels(xs, fontsize=7)
        ax.set_yticks(range(len(ys)))
        ax.set_yticklabels(ys, fontsize=7)
        ax.set_xlabel(x, fontsize=8)
        ax.set_ylabel(y, fontsize=8)
        if panels:
            ax.set_title(f"{panels} = {pv}", fontsize=8)
    handles = [Patch(color=COLOURS[k], label=k) for k in COLOURS if k in used]
    fig.legend(handles=handles, loc="upper center", ncol=len(handles), fontsize=7, bbox_to_anchor=(0.5, 1.08))
    group = f", {spec['group']}" if spec["group"] else ""
    fig.suptitle(f"{meta['name']}{group}: outcome of every run", fontsize=10, y=1.14)
    fig.savefig(os.path.join(d, stem + ".png"), dpi=110, bbox_inches="tight")
    plt.close(fig)
    with open(os.path.join(d, stem + ".csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([panels or "panel", x, y, "name", "outcome", "cause", "t_end_s"])
        w.writerows(out)
    return stem + ".png"


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    d = sys.argv[1]
    with open(os.path.join(d, "sweep.json")) as f:
        meta = json.load(f)
    with open(os.path.join(d, meta["table"]), newline="") as f:
        rows = list(csv.DictReader(f))
    made = [accuracy_chart(d, meta, rows)]
    maps = meta["charts"].get("maps", [])
    for spec in maps:
        stem = "stability_map" + (f"_{spec['group']}" if len(maps) > 1 and spec["group"] else "")
        made.append(stability_map(d, meta, rows, spec, stem))
    made = [m for m in made if m]
    print(f"charts: {', '.join(os.path.join(d, m) for m in made)} (each with its .csv)" if made else "charts: none")


if __name__ == "__main__":
    main()
