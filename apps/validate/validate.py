#!/usr/bin/python3
"""Runs the validation cases and writes docs/validation.md with its figures.

    apps/validate/validate.py [--sph build/apps/sph/sph] [--results results/validation]
                              [--docs docs] [--reference ../shared/reference] [--reuse]

Every run is an ordinary `sph run` of a scene in configs/ (with the overrides in
cases.py) into RESULTS/NAME; --reuse keeps a run whose folder holds a completed run of
the same scene text and overrides (not a changed `sph` binary: rebuild, then run without it). Debian's python3 with python3-numpy and python3-matplotlib.
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import time

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases  # noqa: E402
from cases import G  # noqa: E402
from sphio import frame_near, frames, read_csv, read_rows, read_summary, read_vtu  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


# ---- running -------------------------------------------------------------------------

def run_case(run, args):
    out = os.path.join(args.results, run.name)
    with open(os.path.join(ROOT, run.scene)) as f:  # a changed scene file is a different run
        stamp = json.dumps({"scene": run.scene, "text": f.read(), "sets": run.sets})
    stamp_file = os.path.join(out, "validate_run.json")
    if args.reuse and os.path.exists(stamp_file) and open(stamp_file).read() == stamp:
        if read_summary(out).get("status") == "completed":
            print(f"  {run.name}: reused {out}", flush=True)
            return out
    if os.path.isdir(out):  # sph run would move it aside; a validation rerun replaces it
        shutil.rmtree(out)
    cmd = [args.sph, "run", os.path.join(ROOT, run.scene), "-o", out, "-q"]
    if run.sets:
        cmd += ["--set"] + run.sets
    start = time.time()
    print(f"  {run.name}: {run.about} ...", end="", flush=True)
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    print(f" {time.time() - start:.0f} s", flush=True)
    if done.returncode != 0:
        tail = "\n".join(done.stderr.strip().splitlines()[-5:])
        print(f"    failed (exit {done.returncode}): {tail}", flush=True)
        if not os.path.exists(os.path.join(out, "summary.json")):
            raise SystemExit(f"validate: {run.name} did not run: {' '.join(cmd)}")
    with open(stamp_file, "w") as f:
        f.write(stamp)
    return out


# ---- helpers -------------------------------------------------------------------------

def series(args, name):
    return read_csv(os.path.join(args.results, name, "series.csv"))


def summary(args, name):
    return read_summary(os.path.join(args.results, name))


def ref(args, filename):
    return read_csv(os.path.join(args.reference, filename))


def savefig(fig, args, name):
    path = os.path.join(args.docs, "validation", name)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return f"validation/{name}"


def decorate(ax, xlabel, ylabel, title=None, legend=7):
    """Axis labels with units, a light grid, a title and a legend (font size; None: no legend)."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    if legend:
        ax.legend(fontsize=legend)


def held_time(t, x, level, span):
    """First time from which x stays at or above level for `span` seconds (a sample's time),
    NaN if never: a wave's arrival, where first_time also takes a splash ahead of it."""
    w = x >= level
    for i in np.nonzero(w)[0]:
        if w[i:np.searchsorted(t, t[i] + span)].all():
            return float(t[i])
    return math.nan


def first_time(t, x, level):
    """First time x reaches level (linear between samples), NaN if never."""
    above = np.nonzero(x >= level)[0]
    if len(above) == 0:
        return math.nan
    i = above[0]
    if i == 0:
        return t[0]
    return t[i - 1] + (level - x[i - 1]) * (t[i] - t[i - 1]) / (x[i] - x[i - 1])


# ---- fronts against the classic collapses ---------------------------------------------

def front_errors(args, run, refname, a, tscale, delay=0.0):
    """Relative errors (Z_sph - Z_exp) / Z_exp at the data's times, the simulation delayed by `delay` s."""
    s, d = series(args, run), ref(args, refname)
    t_exp = d["T"] / tscale
    out = {}
    for col in ("front", "front_joined"):
        z_sph = np.interp(t_exp - delay, s["t"], s[col] / a)
        out[col] = (z_sph - d["Z"]) / d["Z"]
    return d, out


def best_delay(args, datasets):
    """The one delay (s) that minimises the rms relative front error over `datasets`."""
    delays = np.linspace(0.0, 0.05, 501)
    rms = []
    for dl in delays:
        e = np.concatenate([front_errors(args, *ds[:4], delay=dl)[1]["front_joined"] for ds in datasets])
        rms.append(np.sqrt(np.mean(e ** 2)))
    return delays[int(np.argmin(rms))]


def fronts(args, md):
    mm = [ds for ds in cases.FRONT_DATA if ds[0].startswith("martin_moyce")]
    delay = best_delay(args, mm)
    rows, results, halves, delayed = [], {}, [], {}
    fig, axes = plt.subplots(1, len(cases.FRONT_DATA), figsize=(4.2 * len(cases.FRONT_DATA), 3.8))
    for ax, (run, refname, a, tscale, label, tlabel) in zip(axes, cases.FRONT_DATA):
        d, err = front_errors(args, run, refname, a, tscale)
        _, err_d = front_errors(args, run, refname, a, tscale, delay=delay)
        e, half = 100 * err["front_joined"], len(d["T"]) // 2
        halves.append((label, np.mean(e[:half]), np.mean(e[half:])))
        s = series(args, run)
        worst = 100 * np.max(np.abs(err["front_joined"]))
        worst_plain = 100 * np.max(np.abs(err["front"]))
        worst_d = 100 * np.max(np.abs(err_d["front_joined"]))
        mean = 100 * np.mean(err["front_joined"])
        results[label], delayed[label] = worst, worst_d
        rows.append(f"| {label} | {len(d['T'])} | {d['T'].max():.2f} | {mean:+.1f}% | {worst:.1f}% | "
                    f"{worst_plain:.1f}% | {worst_d:.1f}% | {'yes' if worst <= 10 else 'no'} |")
        T = s["t"] * tscale
        keep = T <= d["T"].max() * 1.1
        ax.plot(T[keep], s["front_joined"][keep] / a, "-", color="C0", label="SPH, joined front")
        ax.plot(T[keep], s["front"][keep] / a, ":", color="C0", lw=1, label="SPH, front (largest x)")
        ax.plot(T[keep] + delay * tscale, s["front_joined"][keep] / a, "--", color="C2", lw=1,
                label=f"SPH delayed {1000 * delay:.0f} ms")
        ax.plot(d["T"], d["Z"], "o", color="k", ms=4, label="experiment")
        decorate(ax, tlabel, "Z = x_front / a" if "Koshizuka" not in label else "Z = x_front / L", label, None)
    axes[0].legend(fontsize=7)
    png = savefig(fig, args, "fronts.png")
    alphas = [0.02] + cases.FRONT_ALPHAS
    alpha_rows, alpha_worst = [], {al: {} for al in alphas}
    for run, refname, a, tscale, label, _ in cases.FRONT_DATA:
        cells = []
        for al in alphas:
            name = run if al == 0.02 else f"{run}_alpha{al:g}"
            e = 100 * front_errors(args, name, refname, a, tscale)[1]["front_joined"]
            alpha_worst[al][label] = np.max(np.abs(e))
            cells.append(f"{np.mean(e):+.1f}%, worst {np.max(np.abs(e)):.1f}%")
        alpha_rows.append(f"| {label} | " + " | ".join(cells) + " |")

    # The same scenes without the scheme's wall friction: errors, and the worst with one delay
    # fitted to both Martin & Moyce data sets of those runs, as above.
    slip_data = [(f"{ds[0]}_no_friction",) + tuple(ds[1:]) for ds in cases.FRONT_DATA]
    delay_slip = best_delay(args, [ds for ds in slip_data if ds[0].startswith("martin_moyce")])
    friction_rows, slip_worst, slip_worst_d = [], {}, {}
    for (run, refname, a, tscale, label, _), (run_s, *_rest) in zip(cases.FRONT_DATA, slip_data):
        e1 = 100 * front_errors(args, run, refname, a, tscale)[1]["front_joined"]
        e0 = 100 * front_errors(args, run_s, refname, a, tscale)[1]["front_joined"]
        e0d = 100 * front_errors(args, run_s, refname, a, tscale, delay=delay_slip)[1]["front_joined"]
        half = len(e0) // 2
        slip_worst[label], slip_worst_d[label] = np.max(np.abs(e0)), np.max(np.abs(e0d))
        friction_rows.append(f"| {label} | {np.mean(e1):+.1f}%, worst {np.max(np.abs(e1)):.1f}% | "
                             f"{np.mean(e0):+.1f}%, worst {np.max(np.abs(e0)):.1f}% | "
                             f"{np.mean(e0[:half]):+.1f}% and {np.mean(e0[half:]):+.1f}% | "
                             f"{np.max(np.abs(e0d)):.1f}% |")

    mdbc_fronts, mdbc_moves = [], []  # moves: (mean, worst) against the scheme's, in points
    for run, refname, a, tscale, label, _ in cases.FRONT_DATA:
        e = 100 * front_errors(args, f"{run}_mdbc", refname, a, tscale)[1]["front_joined"]
        e1 = 100 * front_errors(args, run, refname, a, tscale)[1]["front_joined"]
        mdbc_fronts.append(f"{label} {np.mean(e):+.1f}%, worst {np.max(np.abs(e)):.1f}%")
        mdbc_moves.append((np.mean(e) - np.mean(e1), np.max(np.abs(e)) - np.max(np.abs(e1))))

    square_dx, square_a = scene_dx(args, "martin_moyce_square"), 0.05715

    def nu_art(alpha):  # Monaghan's equivalent viscosity in 2D, the square scene: h = 1.3 dx, c0 = 20 sqrt(g a)
        return alpha * 1.3 * square_dx * 20 * math.sqrt(G * square_a) / 8
    md += [
        "## Fronts of the classic collapses",
        "",
        "Each scene runs the column released at once at t = 0. Front: the largest x of fluid within the scene's "
        "`front_band` of the floor (5 mm for Martin & Moyce, 10 mm for Koshizuka & Oka); joined front: the same "
        "through gaps narrower than the kernel support only, so a droplet ahead of the tongue is not the front. "
        "Error: (Z_sph - Z_exp) / Z_exp at each data point, the largest over the record.",
        "",
        f"![fronts]({png})",
        "",
        "| data set | points | to T | mean error | worst error | worst, plain front | worst, delayed | within 10% |",
        "|---|---|---|---|---|---|---|---|",
    ] + rows + [
        "",
        f"SPH runs ahead of the experiments. Martin & Moyce burst a paper diaphragm, which frees the column over "
        f"a few milliseconds: the one delay that best fits both Martin & Moyce data sets together is "
        f"**{1000 * delay:.1f} ms** (column 'worst, delayed': every data set with that delay, fitted once, "
        f"not per case). Mean error over the first and the second half of each record: "
        + "; ".join(f"{label} {early:+.1f}% and {late:+.1f}%" for label, early, late in halves)
        + ". Where the second half's error is the larger, the front runs faster than the experiment's all along "
        "its record, which a delay at the release does not mend.",
        "",
        "**How much the artificial viscosity slows the fronts.** The same scenes with alpha raised from the "
        "scheme's 0.02 (mean and worst error, as above):",
        "",
        "| data set | " + " | ".join(f"alpha = {a:g}" for a in alphas) + " |",
        "|---|" + "---|" * len(alphas),
    ] + alpha_rows + [
        "",
        "With dynamic boundary particles the artificial viscosity acts between the fluid and the floor's "
        "particles too, so raising alpha brakes the tongue on the floor as well as inside the fluid. Its "
        f"equivalent kinematic viscosity, alpha h c0 / 8 in 2D, is {nu_art(0.02):.1e} m^2/s at alpha = 0.02 and "
        f"{nu_art(0.3):.1e} m^2/s at 0.3 in the Martin & Moyce square scene (h = 1.3 dx, c0 = 20 sqrt(g a)), "
        "against water's 1e-6: a numerical friction that scales with h, not a model of the experiment's "
        "floor, so the recommended scheme keeps 0.02 and the fronts' target is reported missed rather than "
        "met by choosing alpha; the floor's own friction is the wall function's (below).",
        "",
        "**The floor's friction.** The scheme has the turbulent shear stress of a smooth floor "
        "(`physics.wall_friction: log_law`, docs/physics.md: the log law's rho u*^2 on every element of the "
        "walls, with kappa = 0.41, B = 5.2 and water's nu, nothing fitted). The same scenes without it, a "
        "floor that only the artificial viscosity brakes; the last column delays those runs by the one delay "
        f"fitted to both Martin & Moyce data sets of them, {1000 * delay_slip:.1f} ms:",
        "",
        "| data set | scheme (mean, worst) | no wall friction (mean, worst) | no friction: mean over the "
        "first and second half | no friction, delayed: worst |",
        "|---|---|---|---|---|",
    ] + friction_rows + [
        "",
        "The friction slows every front, most in the second half of each record, where the tongue is "
        "longest and thinnest. It leaves the worst errors, early in the records where the release is: "
        "without it the worst are "
        + ", ".join(f"{slip_worst[label]:.1f}%" for label in slip_worst)
        + ", delayed "
        + ", ".join(f"{slip_worst_d[label]:.1f}%" for label in slip_worst_d)
        + ". What the model still leaves out and the experiments have: the air, a boundary layer still "
        "growing behind the tip (the law takes one in equilibrium with the flow above it), and the "
        "diaphragm's release.",
        "",
        "**The floor's wall model.** The same scenes with mDBC walls instead of DBC's (the scheme otherwise; "
        "mDBC closes the gap that grows under DBC's floor where water arrives moving, SPHERIC test 2 below), "
        "mean and worst error: " + "; ".join(mdbc_fronts) + f". Against DBC's floor the means move by "
        f"{min(m for m, _ in mdbc_moves):+.1f} to {max(m for m, _ in mdbc_moves):+.1f} points and the worst errors "
        f"by {min(w for _, w in mdbc_moves):+.1f} to {max(w for _, w in mdbc_moves):+.1f}.",
        "",
    ]
    return {"worst": results, "delay": delay, "delayed": delayed, "halves": halves,
            "alpha_worst": alpha_worst[max(alphas)], "alpha_max": max(alphas)}


# ---- the thesis' tables 6.2-6.4 --------------------------------------------------------

def thesis_tables(args, md):
    d = read_thesis_fronts(args)
    rows, probe_times = [], []  # probe_times: (x (m), thesis' t, our arrival (s))
    no_worse, missed = [], []  # missed: (case, alpha, t, x_exp, its error, ours) where ours is the larger
    sq = ref(args, "martin_moyce_1952_square.csv")
    mm_g1 = [100 * 0.114 * np.interp(t * math.sqrt(G / 0.114), sq["T"], sq["Z"]) for t in (0.1, 0.2)]
    for case, alpha, t, x_exp, x_th in d:
        run = {"cruchaga_g1": "cruchaga_g1_a", "cruchaga_g2": "cruchaga_g2_a"}.get(case)
        run = f"{run}{int(round(alpha * 10))}" if run else "lobovsky_h300_a01"
        s = series(args, run)
        x_sph = 100 * np.interp(t, s["t"], s["front_joined"])
        e_th = 100 * (x_exp - x_th) / x_exp
        e_us = 100 * (x_exp - x_sph) / x_exp
        ok = abs(e_us) <= abs(e_th) + 1e-9
        no_worse.append(ok)
        if not ok:
            missed.append((case, alpha, t, x_exp, e_th, e_us))
        rows.append(f"| {case} | {alpha:g} | {t:g} | {x_exp:g} | {x_th:g} | {e_th:+.1f}% | {x_sph:.1f} | "
                    f"{e_us:+.1f}% | {'yes' if ok else 'no'} |")
        if case == "lobovsky_h300":
            arrival = first_time(s["t"], s["front_joined"], x_exp / 100)
            probe_times.append((x_exp / 100, t, arrival))
    unit = math.sqrt(G / cases.LOBOVSKY_H)
    fit_rows = [f"| {x:g} m | {t:g} s | {arrival:.3f} s | {t * unit:.2f} | {arrival * unit:.2f} |"
                for x, t, arrival in probe_times]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    for ax, case in zip(axes, ("cruchaga_g1", "cruchaga_g2", "lobovsky_h300")):
        pts = [r for r in d if r[0] == case]
        for k, alpha in enumerate(sorted({r[1] for r in pts})):
            run = "lobovsky_h300_a01" if case == "lobovsky_h300" else f"{case}_a{int(round(alpha * 10))}"
            s = series(args, run)
            ax.plot(s["t"], 100 * s["front_joined"], "-", color=f"C{k}", lw=1, label=f"SPH, alpha = {alpha:g}")
            mine = [r for r in pts if r[1] == alpha]
            ax.plot([r[2] for r in mine], [r[4] for r in mine], "^", color=f"C{k}", mfc="none", ms=6,
                    label=f"2D-SPHysics (thesis), alpha = {alpha:g}")
        ax.plot([r[2] for r in pts], [r[3] for r in pts], "ko", ms=5, label="experiment (thesis' x_exp)")
        ax.set_xlim(0, max(r[2] for r in pts) * 1.3)
        decorate(ax, "t (s)", "front (cm from the back wall)", case, 6)
    png = savefig(fig, args, "thesis_fronts.png")
    md += [
        "## The thesis' tables 6.2-6.4",
        "",
        "The thesis' own formula, error = 100 (x_exp - x_sph) / x_exp, at its times, with its x_exp and its "
        "artificial viscosity alpha; our x_sph is the joined front (cm from the back wall). The rest of the "
        "scheme is the recommended one (below), not 2D-SPHysics'.",
        "",
        f"![thesis fronts]({png})",
        "",
        "| case | alpha | t (s) | x_exp (cm) | 2D-SPHysics (cm) | its error | ours (cm) | our error | no larger |",
        "|---|---|---|---|---|---|---|---|---|",
    ] + rows + [
        "",
        f"Our error is no larger than the thesis' at {sum(no_worse)} of {len(no_worse)} times. "
        f"Geometry 1 is a square column, a = 0.114 m: Martin & Moyce's square-column data scaled to it put the "
        f"front at {mm_g1[0]:.1f} cm at 0.1 s and {mm_g1[1]:.1f} cm at 0.2 s, where the thesis' experiment "
        "gives 19 and 29 cm: at 0.2 s that experiment is slower than Martin & Moyce's, and our front, which "
        "runs a few percent ahead of Martin & Moyce's (above), is further from it than 2D-SPHysics' was.",
        "",
        "Do the Lobovsky times fit the H = 300 mm case? Its x_exp are the experiment's water-level probes "
        "(../shared/reference/README.md), so the table gives the times the front reaches them. Our release at "
        "once (alpha = 0.1) reaches them at:",
        "",
        "| probe | thesis' time | our arrival | thesis' t sqrt(g/H) | ours |",
        "|---|---|---|---|---|",
    ] + fit_rows + [
        "",
        lobovsky_arrivals_text(probe_times) + " The scenes are not tuned to absorb either.",
        "",
    ]
    return {"n": sum(no_worse), "total": len(no_worse), "missed": missed, "g1_scaled": mm_g1}


def lobovsky_arrivals_text(probe_times):
    """What the thesis' Lobovsky probe times say against the release at once: which probes the
    experiment reaches first."""
    unit = math.sqrt(G / cases.LOBOVSKY_H)
    early = [(x, t, a) for x, t, a in probe_times if t < a]
    late = [(x, t, a) for x, t, a in probe_times if t >= a]
    def listed(group, first_ours):
        pairs = [(a, t) if first_ours else (t, a) for _, t, a in group]
        other = "the experiment's" if first_ours else "our"
        return (", ".join(f"{x:g} m" for x, _, _ in group) + " first (" +
                ", ".join(f"{p * unit:.2f} against {other} {q * unit:.2f}" for p, q in pairs) + ")")
    text = []
    if early:
        text.append(f"The experiment's front reaches the probes at {listed(early, False)}")
    if late:
        text.append(f"ours reaches {listed(late, True)}")
    return ("; ".join(text) + ", in t sqrt(g/H). A lifted gate should make the experiment's fronts later, "
            "not earlier (the scheme's own gated runs reach the first probe after its instant release: the gate "
            "section below), and so should a probe that reads wet only once the layer is a few millimetres deep: "
            "what brings the measured front to the probes near the column first is not in the model (SPHERIC "
            "test 2, below, shows the same near its door).")


def read_thesis_fronts(args):
    """(case, alpha, t (s), x_exp (cm), x_sph of the thesis (cm)) of tables 6.2-6.4."""
    return [(r["case"], float(r["alpha"]), float(r["t_s"]), float(r["x_exp_cm"]), float(r["x_sph_thesis_cm"]))
            for r in read_rows(os.path.join(args.reference, "thesis_front_positions.csv"))]


# ---- Lobovsky: pressure at the downstream wall ------------------------------------------

def moving_average(t, p, window):
    """Mean over the past `window` seconds, like a sensor's filter (uniform samples)."""
    n = max(1, int(round(window / np.median(np.diff(t)))))
    c = np.cumsum(np.insert(p, 0, 0.0))
    out = np.empty_like(p)
    for i in range(len(p)):
        lo = max(0, i - n + 1)
        out[i] = (c[i + 1] - c[lo]) / (i + 1 - lo)
    return out


def falls_with_resolution(studies):
    """How the first contact's unfiltered maximum and averaged peak go from the coarsest to the
    finest study (studies in order of falling dx): a phrase, true to the numbers."""
    def trend(key):
        v = [x[key] for x in studies]
        if all(b < a for a, b in zip(v, v[1:])):
            return "falls at every refinement"
        if v[-1] == min(v):
            return "is lowest at the finest resolution, though not falling at every refinement"
        return "does not fall with refinement"
    return f"the unfiltered maximum {trend('raw_peak')}, the averaged peak {trend('peak_p')}"


def front_arrival(t, front, x):
    """First time the front reaches x (NaN if it never does)."""
    reached = np.nonzero(np.nan_to_num(front, nan=-1.0) >= x)[0]
    return t[reached[0]] if len(reached) else float("nan")


GATE_HEADING = "## Lobovsky et al. (2014): a gate lifted against an instant release"


def gate(args, md):
    """The Lobovsky tank released at once and by a gate at two speeds: fronts and sensor 2."""
    H = 0.3
    d = ref(args, "lobovsky_2014_H300_sensor2_percentiles.csv")
    runs = list(zip(cases.GATE_RUNS, ("instant release", "gate at 1.5 m/s", "gate at 0.75 m/s"), ("k-", "C3-", "C0-")))
    scale = 1000 * G * H
    dw = d["tstar"] < 3.5
    med_t = d["tstar"][int(np.argmax(np.where(dw, d["median"], -np.inf)))]
    rise = d["tstar"][np.argmax(d["median"] > 0.2)]  # the experiment's arrival at sensor 2
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4))
    rows, got = [], {}
    for name, label, style in runs:
        s = series(args, name)
        tstar = s["t"] * math.sqrt(G / H)
        ax1.plot(tstar, s["front"] / H, style, lw=1, label=label)
        p2 = moving_average(s["t"], np.nan_to_num(s["p_sensor2"]) / scale, 1e-3)
        ax2.plot(tstar, p2, style, lw=1, label=label)
        window = tstar < 3.5
        i = int(np.argmax(np.where(window, p2, -np.inf)))
        arrivals = [front_arrival(tstar, s["front"], x) for x in (0.865, 1.114, 1.3625)]
        wet = tstar[np.argmax(np.isfinite(s["p_sensor2"]))]
        got[name] = dict(t=tstar, front=s["front"], wet=wet, peak_t=tstar[i], peak=p2[i],
                         low=np.min(np.where(window, p2, np.inf)))
        rows.append(f"| {label} | " + " | ".join(f"{a:.3f}" for a in arrivals) +
                    f" | {wet:.3f} | {tstar[i]:.3f} ({100 * (tstar[i] - med_t) / med_t:+.1f}%) | {p2[i]:.2f} | "
                    f"{got[name]['low']:.2f} |")
    ax2.fill_between(d["tstar"], d["p2_5"], d["p97_5"], color="0.85", label="experiment, 2.5-97.5%")
    ax2.plot(d["tstar"], d["median"], "k:", lw=0.8, label="experiment, median")
    ax1.set_xlim(0, 3.0)
    ax2.set_xlim(1.5, 4.0)
    decorate(ax1, "t sqrt(g/H)", "front / H", "the front along the floor")
    decorate(ax2, "t sqrt(g/H)", "p / (rho g H), 1 ms filter", "sensor 2 (15 mm)")
    png = savefig(fig, args, "lobovsky_gate.png")
    inst, fast, slow = (got[n] for n, _, _ in runs)
    # When the fast gate's front falls behind the instant release's for good (on the
    # instant run's times).
    behind = np.interp(inst["t"], fast["t"], fast["front"]) < inst["front"] - 0.01 * H
    late = inst["t"][len(behind) - np.argmax(~behind[::-1])] if behind[-1] else float("nan")
    ahead = np.max(np.interp(inst["t"], fast["t"], fast["front"]) - inst["front"]) / H
    md += [
        GATE_HEADING,
        "",
        "configs/lobovsky_h300_gate.yaml: the Lobovsky scene above at H/100 (dx = 3 mm) with the column held by a "
        "gate (a solid, geometry.solids, two particle rows at the column's face) that rises from t = 0 at 1.5 m/s, "
        "and the same at 0.75 m/s, against the instant release of configs/lobovsky_h300.yaml at the same dx "
        f"(run {cases.GATE_RUNS[0]}). The gate's speed in the "
        "experiment is not in ../shared/reference; 1.5 m/s clears the column within the Lauber & Hager (1998) "
        "criterion for an instant release (sqrt(2H/g) = 0.247 s), 0.75 m/s does not. Times in t sqrt(g/H), "
        "from the start of the release (the gate's start).",
        "",
        f"![Lobovsky gate]({png})",
        "",
        "| release | front reaches 0.865 m | 1.114 m | 1.3625 m | sensor 2 wet | sensor 2 peak (the median's: "
        f"{med_t:.3f}) | peak p / (rho g H) | lowest p / (rho g H) |",
        "|---|---|---|---|---|---|---|---|",
    ] + rows + [
        "",
        f"What it says. The experiment's median first passes 0.2 rho g H at sensor 2 at {rise:.3f}; the instant "
        f"release wets the sensor at {inst['wet']:.3f} ({inst['wet'] - rise:+.3f}), the gate at 1.5 m/s at "
        f"{fast['wet']:.3f} ({fast['wet'] - rise:+.3f}) and at 0.75 m/s at {slow['wet']:.3f} "
        f"({slow['wet'] - rise:+.3f}). The gate first lets the water out under it as a jet driven by the whole "
        f"column's head, so the gated front leads the instant one by up to {ahead:.2f} H early on, then falls "
        + (f"behind it for good from t sqrt(g/H) = {late:.2f}, " if np.isfinite(late) else "behind it, ")
        + "as the column's upper part is held back while the gate clears it. "
        + ("A gate at 1.5 m/s thus delays the impact more than the experiment's own lag behind an instant "
           "release, so the experiment's gate cleared the column faster than 1.5 m/s or its effect is smaller "
           "than this model gives it; the instant release stays the reference scene. "
           if abs(fast["wet"] - rise) > abs(inst["wet"] - rise) else
           "The gate at 1.5 m/s brings the arrival closer to the experiment's than the instant release. ")
        + f"At the first contact the filtered signal swings down to {fast['low']:.1f} (1.5 m/s), "
        f"{slow['low']:.1f} (0.75 m/s) and {inst['low']:.1f} (instant) rho g H: the weakly compressible "
        "model's water hammer and its tensile rebound (docs/validation.md, Lobovsky above), which a real "
        "sensor under an air cushion does not see; its size varies from run to run with how the tongue's "
        "first particles meet the wall.",
        "",
    ]


SPHERIC_HEADING = "## SPHERIC test 2 (Kleefsman et al. 2005): the 3D dam break against a box"
SPHERIC_WET = 0.01  # m: a gauge is wet from the first time it reads this (half a particle layer at dx = 0.02 m)
SPHERIC_FILTER = 0.005  # s: moving average applied alike to measured and computed pressures
SPHERIC_HELD = 0.1  # s: how long a gauge must stay wet for its arrival to be the wave's, not a splash's
# s: where H4's fall from its own start is compared: the reservoir draining, before the wave
# reflected from the far wall (x = 3.22 m) is back at H4 (about 0.78 s at sqrt(g H)).
SPHERIC_DRAWDOWN = (0.1, 0.6)


def measured_h4_start(d):
    """The measured H4 level at the release (m): its mean over the first 10 ms of the record."""
    return float(np.mean(d["H4_m"][d["t_s"] < 0.01]))


SPHERIC_FACE = 0.403 * 0.161  # m^2: the box's upstream face (y span x height)


def ringing(t, p, start, span=0.04):
    """The dominant period (s) and rms amplitude (Pa) of p about its mean over [start, start + span]
    (uniform samples; a zero-padded FFT, periods between 1 and 20 ms)."""
    w = (t >= start) & (t < start + span)
    x = p[w] - np.mean(p[w])
    dt = float(np.median(np.diff(t[w])))
    freq = np.fft.rfftfreq(8 * len(x), dt)
    power = np.abs(np.fft.rfft(x, 8 * len(x))) ** 2
    band = (freq >= 50.0) & (freq <= 1000.0)
    return float(1.0 / freq[band][np.argmax(power[band])]), float(np.sqrt(np.mean(x ** 2)))


def first_peak(t, p, lo=0.3, hi=0.7):
    """The largest value of p in [lo, hi) s (the first impact on the box) and its time."""
    w = (t >= lo) & (t < hi)
    i = int(np.argmax(np.where(w, p, -np.inf)))
    return float(p[i]), float(t[i])


def drawdown_lag(d, s):
    """The shift (s) that best lays the computed fall of H4 from its own start on the measured
    fall over SPHERIC_DRAWDOWN (least squares, 1 ms steps), and the rms misfit (m) there:
    positive when the computed reservoir drains later. The fall, not the level: the lattice
    column starts about 1 cm below the measured level, which a level comparison would mix in."""
    t = d["t_s"]
    w = (t >= SPHERIC_DRAWDOWN[0]) & (t <= SPHERIC_DRAWDOWN[1])
    fall_e = measured_h4_start(d) - d["H4_m"][w]
    shifts = np.arange(-0.05, 0.1005, 0.001)
    rms = [np.sqrt(np.mean((s["h_H4"][0] - np.interp(t[w] + tau, s["t"], s["h_H4"]) - fall_e) ** 2))
           for tau in shifts]
    k = int(np.argmin(rms))
    return float(shifts[k]), float(rms[k])


def spheric_picture(args, run, t, box):
    """A 3D view of the fluid particles at the frame nearest t, coloured by speed."""
    from mpl_toolkits.mplot3d.art3d import Line3DCollection  # noqa: F401 (registers the 3d projection)
    t_f, path = frame_near(os.path.join(args.results, run), t)
    f = read_vtu(path)
    fluid = f["kind"] == 0
    x, v = f["Points"][fluid], np.linalg.norm(f["velocity"][fluid], axis=1)
    fig = plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(projection="3d")
    sc = ax.scatter(x[:, 0], x[:, 1], x[:, 2], c=v, s=0.4, cmap="viridis", vmin=0, vmax=4, depthshade=False,
                    linewidths=0)
    (x0, y0, z0), (x1, y1, z1) = box
    edges = [((x0, y0, z0), (x1, y0, z0)), ((x0, y1, z0), (x1, y1, z0)), ((x0, y0, z1), (x1, y0, z1)),
             ((x0, y1, z1), (x1, y1, z1)), ((x0, y0, z0), (x0, y1, z0)), ((x1, y0, z0), (x1, y1, z0)),
             ((x0, y0, z1), (x0, y1, z1)), ((x1, y0, z1), (x1, y1, z1)), ((x0, y0, z0), (x0, y0, z1)),
             ((x1, y0, z0), (x1, y0, z1)), ((x0, y1, z0), (x0, y1, z1)), ((x1, y1, z0), (x1, y1, z1))]
    for a, b in edges:
        ax.plot(*zip(a, b), color="C3", lw=1.2)
    for (a, b) in [((0, 0, 0), (3.22, 0, 0)), ((0, 1, 0), (3.22, 1, 0)), ((0, 0, 0), (0, 1, 0)),
                   ((3.22, 0, 0), (3.22, 1, 0)), ((0, 1, 0), (0, 1, 1)), ((0, 0, 0), (0, 0, 1))]:
        ax.plot(*zip(a, b), color="0.5", lw=0.8)
    ax.set_xlim(0, 3.22)
    ax.set_ylim(0, 1)
    ax.set_zlim(0, 1)
    ax.set_box_aspect((3.22, 1, 1))
    ax.view_init(elev=28, azim=-62)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(f"t = {t_f:.2f} s: {len(x)} fluid particles, coloured by speed", fontsize=9)
    fig.colorbar(sc, ax=ax, shrink=0.5, pad=0.1, label="|v| (m/s)")
    return savefig(fig, args, f"spheric_t{t:.1f}.png".replace(".", "_", 1))


def h4_errors(d, early, s):
    """The computed H4 level's relative error against the measured, at the measured times `early`."""
    return (np.interp(d["t_s"][early], s["t"], s["h_H4"]) - d["H4_m"][early]) / d["H4_m"][early]


def spheric_mdbc(args, d, early, arrivals, h4_dbc, h4_dbc_2d, measured_peaks):
    """The paragraph on the 3D case (and the 2D section at its dx) with mDBC walls: the
    reservoir's drain (H4), the arrivals, the first impact, and what the gauge at H1 reads.
    h4_dbc, h4_dbc_2d: H4's largest errors with DBC (3D, 2D at 20 mm); measured_peaks: P1-P4's
    first peaks (Pa, 5 ms average), as spheric() has them."""
    run, run2 = cases.SPHERIC_MDBC_RUNS
    s, sm = series(args, run), summary(args, run)
    arr = {n: first_time(s["t"], s[f"h_{n}"], SPHERIC_WET) for n in ("H1", "H2", "H3")}
    err, err2 = h4_errors(d, early, s), h4_errors(d, early, series(args, run2))
    peaks = []
    for k, pe in enumerate(measured_peaks, start=1):
        ps = first_peak(s["t"], moving_average(s["t"], np.nan_to_num(s[f"p_P{k}"]), SPHERIC_FILTER))[0]
        peaks.append(f"P{k} {ps:.0f} Pa ({100 * (ps - pe) / pe:+.0f}%)")
    # What wets H1 early: the fluid within the kernel's support of its vertical line in the
    # first frame after the gauge reads wet, in this run and in the DBC one.
    support = 2.0 * resolved_number(args, run, "h_over_dx") * scene_dx(args, run)
    later = [tf for tf in frames(os.path.join(args.results, run)) if tf[0] >= arr["H1"]]
    foot = gauge_foot(args, run, "H1")  # on the tank's centre line
    t_f, path = later[0]
    near = []
    for name, frame in ((run, path), ("spheric_test2", frame_near(os.path.join(args.results, "spheric_test2"), t_f)[1])):
        f = read_vtu(frame)
        x = f["Points"][f["kind"] == 0]
        on = np.hypot(x[:, 0] - foot[0], x[:, 1] - foot[1]) < support
        near.append(x[on, 2])
    z = near[0]
    # How far off the floor the flowing water stands: the 1st percentile of the fluid's z
    # over the runway (x = 1.2-1.9 m, where the water arrived moving) and in the reservoir
    # (x = 2.0-2.6 m, where it started at rest), across the box's width, at t = 0.5 s.
    lift = {}
    for name in ("spheric_test2", run):
        f = read_vtu(frame_near(os.path.join(args.results, name), 0.5)[1])
        x = f["Points"][f["kind"] == 0]
        lift[name] = [float(np.percentile(x[(x[:, 0] > x0) & (x[:, 0] < x1) & (np.abs(x[:, 1] - foot[1]) < 0.3), 2], 1))
                      for x0, x1 in ((1.2, 1.9), (2.0, 2.6))]
    where = (f"{len(z)} fluid particles within the kernel's support of its line, at z = {z.min():.2f} to "
             f"{z.max():.2f} m" if len(z) else "no fluid within the kernel's support of its line")
    return float(np.max(np.abs(err))), (
        "**The walls against the reservoir's drain.** The same 3D case with mDBC walls (`physics.boundary: mdbc`, "
        "docs/physics.md; everything else as the scene) drains the reservoir closer to the measured: H4's largest "
        f"error over the first 2 s is {100 * np.max(np.abs(err)):.1f}% (rms {100 * np.sqrt(np.mean(err ** 2)):.1f}%) "
        f"against DBC's {100 * h4_dbc:.1f}%, and the 2D section at the same dx gives "
        f"{100 * np.max(np.abs(err2)):.1f}% against {100 * h4_dbc_2d:.1f}%. DBC's floor holds "
        "water that arrives moving further off it: at t = 0.5 s the lowest fluid over the runway (x = 1.2-1.9 m; "
        f"the 1st percentile of z) stands at {lift['spheric_test2'][0]:.3f} m over DBC's floor and "
        f"{lift[run][0]:.3f} m over mDBC's, while in the reservoir, where the water started at rest, at "
        f"{lift['spheric_test2'][1]:.3f} and {lift[run][1]:.3f} m (the lattice put it at dx/2 = {0.5 * scene_dx(args, run):.3f} m): "
        "the gap that grows under DBC's walls as their density follows the flow's compression, which mDBC "
        "(English et al. 2022) was built to close. The rest does not follow: arrivals at H3 and H2 at "
        f"{arr['H3']:.3f} and {arr['H2']:.3f} s (DBC {arrivals['H3'][1]:.3f} and {arrivals['H2'][1]:.3f} s), first "
        f"peaks {', '.join(peaks)} ({SPHERIC_FILTER * 1000:.0f} ms average), and H1 reads {SPHERIC_WET * 100:.0f} cm "
        f"from {arr['H1']:.3f} s ({100 * (arr['H1'] - arrivals['H1'][0]) / arrivals['H1'][0]:+.0f}%; measured "
        f"{arrivals['H1'][0]:.3f} s): at t = {t_f:.2f} s, the first frame after, {where}, water thrown over the "
        f"box and falling across the gauge's line (the DBC run has {len(near[1])} there then), while the measured "
        f"gauge stays dry until {arrivals['H1'][0]:.3f} s. It ran {sm['steps']} steps in "
        f"{sm['wall_seconds'] / 60:.1f} min on {sm['threads']} threads, and {sm.get('particles_out', 0)} fluid "
        "particles passed through the box's walls and were removed (mDBC's known corner leak, docs/physics.md). "
        "The scheme keeps DBC: mDBC would trade the H1 target for the H4 one."
    )


# The classic collapses' columns: height over width (H = ratio x a), for their fronts'
# time to go as far as SPHERIC's H3 stands from the door, in units of H.
FRONT_COLUMN_RATIO = {"martin_moyce_2to1": 2.0, "martin_moyce_square": 1.0, "koshizuka_oka": 2.0}
SPHERIC_H = 0.55  # m: the reservoir's depth
SPHERIC_H3_FROM_DOOR = 1.992 - 1.488  # m


def spheric_time_origin(args, arrivals, section_h3):
    """The paragraph on the data's time origin: how long the classic experiments' fronts and
    this scheme's take to run as far from the column as H3 stands from the door, in
    t sqrt(g/H), against the MARIN gauge's arrival at H3. Returns the paragraph's lines and
    (MARIN's time, the classic data's shortest and longest)."""
    reach = SPHERIC_H3_FROM_DOOR / SPHERIC_H  # in units of the column's height
    rows, data_t, sph_t = [], [], []
    for run, refname, a, tscale, label, _ in cases.FRONT_DATA:
        height = FRONT_COLUMN_RATIO[run] * a
        d, s = ref(args, refname), series(args, run)
        z = 1.0 + reach * height / a  # x_front / a there
        unit = math.sqrt(G / height)
        t_data = float(np.interp(z, d["Z"], d["T"])) / tscale * unit
        t_sph = front_arrival(s["t"], s["front_joined"] / a, z) * unit
        data_t.append(t_data)
        sph_t.append(t_sph)
        rows.append(f"| {label} | {1 / FRONT_COLUMN_RATIO[run]:g} | the front (tip) | {t_data:.2f} | {t_sph:.2f} | "
                    f"{100 * (t_sph - t_data) / t_data:+.0f}% |")
    unit = math.sqrt(G / SPHERIC_H)
    te, ts = arrivals["H3"][0] * unit, arrivals["H3"][1] * unit
    rows.append(f"| MARIN (SPHERIC test 2), H3 | {1.228 / SPHERIC_H:.2f} | the gauge reads {100 * SPHERIC_WET:g} cm | "
                f"{te:.2f} | {ts:.2f} | {100 * (ts - te) / te:+.0f}% |")
    to_s = 1000 / unit  # ms per unit of t sqrt(g/H) at H = 0.55 m
    return [
        f"**When did the MARIN water start?** H3 stands {SPHERIC_H3_FROM_DOOR:.3f} m "
        f"({reach:.3f} H) from the door. The table gives, in t sqrt(g/H), the time the classic collapses' "
        "fronts take to run as far from their column, in the data and in the recommended scheme's runs of "
        "those scenes (the fronts section), and the time the MARIN gauge and the 3D case take to read "
        f"{100 * SPHERIC_WET:g} cm at H3 (a gauge reads so only after the tip has passed it):",
        "",
        "| experiment | column width / H | what arrives | data | SPH | SPH against the data |",
        "|---|---|---|---|---|---|",
        *rows,
        "",
        f"Against every classic collapse the scheme arrives first ({min(sph_t):.2f}-{max(sph_t):.2f} against "
        f"{min(data_t):.2f}-{max(data_t):.2f}: a release at once runs ahead of a diaphragm or a plate); against "
        "MARIN's gauge it arrives last, at every resolution of the 2D section too "
        f"({', '.join(f'{t * unit:.2f}' for t in section_h3)}). A wider column does speed its front: the "
        f"scheme's MARIN column, the widest, reads wet at H3 {min(sph_t) - ts:.2f}-{max(sph_t) - ts:.2f} sooner "
        "than its classic columns' tips get as far. The MARIN data do so "
        f"{min(data_t) - te:.2f}-{max(data_t) - te:.2f} sooner than the classic experiments, by the later "
        f"criterion: {to_s * (min(data_t) - te):.0f}-{to_s * (max(data_t) - te):.0f} ms at H = {SPHERIC_H:g} m. "
        "A column let go at t = 0 does not do that. Either the data's t = 0 is later than the moment the door "
        f"began to rise (by some tens of milliseconds: the scheme arrives {ts - te:.2f}, {to_s * (ts - te):.0f} ms, "
        "after the data), or the door's rise let out a faster leading layer than any release at once, which the "
        "scheme's lifted gate does not give (the 2D section with a gate reaches H3 later, above). Lobovsky's gate "
        "experiment, as the thesis reads its probes, also leads the scheme near its column (the thesis' tables) "
        "while its first contact with the far wall agrees with the scheme's (the Lobovsky section): a shift of "
        "its time origin alone would not give both. The report does not shift the data: no offset is documented, "
        "and fitting one would take the H3 target out of the comparison instead of meeting it.",
    ], (te, min(data_t), max(data_t))


def spheric_3d_at(args, run, d, early, arrivals, p1_measured):
    """The 3D case's targets in `run`: its dx, the arrivals at H1-H3 (s), H1's held arrival
    (SPHERIC_HELD) and the measured one, H4's largest error, P1's first peak (Pa, 5 ms
    average) and the wall time (s); and its row of the resolution table (errors against
    `arrivals` and `p1_measured`)."""
    s, sm = series(args, run), summary(args, run)
    arr = {n: first_time(s["t"], s[f"h_{n}"], SPHERIC_WET) for n in ("H1", "H2", "H3")}
    held = held_time(s["t"], s["h_H1"], SPHERIC_WET, SPHERIC_HELD)
    held_e = held_time(d["t_s"], d["H1_m"], SPHERIC_WET, SPHERIC_HELD)
    h4 = float(np.max(np.abs(h4_errors(d, early, s))))
    p1 = first_peak(s["t"], moving_average(s["t"], np.nan_to_num(s["p_P1"]), SPHERIC_FILTER))[0]
    cells = " | ".join(f"{arr[n]:.3f} ({100 * (arr[n] - arrivals[n][0]) / arrivals[n][0]:+.1f}%)"
                       for n in ("H3", "H2", "H1"))
    out = {"dx": scene_dx(args, run), "arr": arr, "held": held, "held_e": held_e, "h4": h4, "p1": p1,
           "wall": sm["wall_seconds"]}
    out["row"] = (f"| {out['dx']:.4g} m | {sm['fluid_particles']:,} + {sm['wall_particles']:,} | {cells} | "
                  f"{held:.3f} ({100 * (held - held_e) / held_e:+.1f}%) | "
                  f"{100 * h4:.1f}% | {p1:.0f} Pa ({100 * (p1 - p1_measured) / p1_measured:+.0f}%) | "
                  f"{sm['wall_seconds'] / 60:.1f} min |")
    return out


def spheric_3d_trend(runs, arrivals, p1_measured):
    """What the 3D runs (coarse to fine) say: which of the errors falls at every refinement,
    and which run stays within the 30-minute budget."""
    errors = {
        "H3's arrival": [abs(r["arr"]["H3"] - arrivals["H3"][0]) for r in runs],
        "H2's": [abs(r["arr"]["H2"] - arrivals["H2"][0]) for r in runs],
        f"H1's (wet for {SPHERIC_HELD:g} s)": [abs(r["held"] - r["held_e"]) for r in runs],
        "H4's largest error": [r["h4"] for r in runs],
        "P1's first peak": [abs(r["p1"] - p1_measured) for r in runs],
    }
    falling = [k for k, v in errors.items() if all(b < a for a, b in zip(v, v[1:]))]
    rest = [k for k in errors if k not in falling]
    over = [r for r in runs if r["wall"] >= 1800]
    if not falling:
        text = (f"None of the errors against the measured ({', '.join(rest)}) falls at every refinement here: "
                "each grows again at a finer dx, so at these dx the 3D numbers are not converged. ")
    else:
        text = (f"Of the errors against the measured, {', '.join(falling)} "
                f"{'falls' if len(falling) == 1 else 'fall'} at every refinement here"
                + (f"; {', '.join(rest)} grow again at a finer dx, so at these dx they are not converged"
                   if rest else "") + ". ")
    if over:
        text += (f"The run at dx = {over[0]['dx']:.4g} m took {over[0]['wall'] / 60:.1f} min on 2 threads, beyond "
                 "the 30-minute budget.")
    return text


def spheric(args, md):
    """SPHERIC test 2: the four gauges and eight pressures against the measurements."""
    run = "spheric_test2"
    s, sm = series(args, run), summary(args, run)
    dx = scene_dx(args, run)
    d = ref(args, "spheric_test2_kleefsman_2005.csv")
    t_end = float(s["t"][-1])
    fig, axes = plt.subplots(2, 2, figsize=(12, 7))
    arrivals = {}
    for k, ax in enumerate(axes.flat, start=1):
        name = f"H{k}"
        ax.plot(d["t_s"], d[f"{name}_m"], "k-", lw=0.6, label="measured")
        ax.plot(s["t"], s[f"h_{name}"], "C3-", lw=1, label="SPH")
        ax.set_xlim(0, min(6.0, t_end))
        decorate(ax, "t (s)", "water level (m)", f"{name}")
        if k < 4:
            te, ts = first_time(d["t_s"], d[f"{name}_m"], SPHERIC_WET), first_time(s["t"], s[f"h_{name}"], SPHERIC_WET)
            arrivals[name] = (te, ts, (ts - te) / te)
    fig.tight_layout()
    png_h = savefig(fig, args, "spheric_heights.png")
    # H4: the level over the first 2 s, on the measured times.
    early = (d["t_s"] <= min(2.0, t_end))
    h4_err = h4_errors(d, early, s)
    h4_max, h4_rms = float(np.max(np.abs(h4_err))), float(np.sqrt(np.mean(h4_err ** 2)))
    lag3, rms3 = drawdown_lag(d, s)
    fig, axes = plt.subplots(2, 4, figsize=(15, 6), sharex=True)
    p_rows, p1, measured_peaks = [], None, []
    for k, ax in enumerate(axes.flat, start=1):
        name = f"P{k}"
        pe = moving_average(d["t_s"], d[f"{name}_Pa"], SPHERIC_FILTER)
        ps_raw = np.nan_to_num(s[f"p_{name}"])
        ps = moving_average(s["t"], ps_raw, SPHERIC_FILTER)
        ax.plot(d["t_s"], pe, "k-", lw=0.6, label="measured")
        ax.plot(s["t"], ps, "C3-", lw=0.9, label="SPH")
        ax.set_xlim(0, min(6.0, t_end))
        decorate(ax, "t (s)" if k > 4 else "", "p (Pa)" if k in (1, 5) else "", name, legend=7 if k == 1 else None)
        # The first impact: the largest value in [0.3, 0.7) s (measured P1: 0.415 s), after
        # the sensors' initial offsets.
        (pk_e, t_e), (pk_s, t_s) = first_peak(d["t_s"], pe), first_peak(s["t"], ps)
        measured_peaks.append(pk_e)
        raw_e, raw_s = first_peak(d["t_s"], d[f"{name}_Pa"])[0], first_peak(s["t"], ps_raw)[0]
        p_rows.append(f"| {name} | {t_e:.3f} | {pk_e:.0f} | {t_s:.3f} | {pk_s:.0f} "
                      f"({100 * (pk_s - pk_e) / pk_e:+.0f}%) | {raw_e:.0f} | {raw_s:.0f} |")
        if k == 1:
            p1 = (pk_e, pk_s, (pk_s - pk_e) / pk_e, t_e, t_s)
    fig.tight_layout()
    png_p = savefig(fig, args, "spheric_pressures.png")
    # After the first contact: P1's ringing, and the face's mean pressure. The computed one is the
    # fluid's force on the box over the upstream face's area; the measured one the mean of P1-P4
    # (one sensor per 4 cm of the face's height, the face taken as uniform across its width).
    c0 = scene_c0(args, run)
    contact = first_time(s["t"], np.nan_to_num(s["p_P1"]), 1000.0)
    ring_period, ring_rms = ringing(s["t"], np.nan_to_num(s["p_P1"]), contact)
    face_raw = -s["F_box_x"] / SPHERIC_FACE
    face_rms = ringing(s["t"], face_raw, contact)[1]
    face_s = first_peak(s["t"], moving_average(s["t"], face_raw, SPHERIC_FILTER))
    face_e = first_peak(d["t_s"], moving_average(d["t_s"], np.mean([d[f"P{k}_Pa"] for k in range(1, 5)], axis=0),
                                                 SPHERIC_FILTER))
    pics = [spheric_picture(args, run, t, ((0.6645, 0.3, 0.0), (0.8245, 0.7, 0.16))) for t in (0.4, 1.0)]
    # The 2D centre-line section: what resolution and the scheme change.
    var = {}
    for v, _, _ in cases.SPHERIC_2D_VARIANTS:
        sv = series(args, f"spheric_test2_2d_{v}")
        var[v] = [first_time(sv["t"], sv[f"h_{n}"], SPHERIC_WET) for n in ("H3", "H2")]
        var[v].append(first_peak(sv["t"], moving_average(sv["t"], np.nan_to_num(sv["p_P1"]), SPHERIC_FILTER))[0])
    res_rows, res = [], []
    for dx2 in cases.SPHERIC_2D_DX:
        name2 = f"spheric_test2_2d_dx{dx2 * 1000:g}mm"
        s2, sm2 = series(args, name2), summary(args, name2)
        arr = [first_time(s2["t"], s2[f"h_{n}"], SPHERIC_WET) for n in ("H3", "H2")]
        pk2, t2 = first_peak(s2["t"], moving_average(s2["t"], np.nan_to_num(s2["p_P1"]), SPHERIC_FILTER))
        e42 = float(np.max(np.abs(h4_errors(d, early, s2))))
        lag2 = drawdown_lag(d, s2)[0]
        res.append((dx2, arr, pk2, e42, lag2))
        res_rows.append(f"| {dx2 * 1000:g} mm | {sm2['fluid_particles']:,} | {arr[0]:.3f} ({100 * (arr[0] - arrivals['H3'][0]) / arrivals['H3'][0]:+.0f}%) | "
                        f"{arr[1]:.3f} ({100 * (arr[1] - arrivals['H2'][0]) / arrivals['H2'][0]:+.0f}%) | {100 * e42:.1f}% | "
                        f"{1000 * lag2:+.0f} ms | "
                        f"{pk2:.0f} Pa at {t2:.3f} s ({100 * (pk2 - p1[0]) / p1[0]:+.0f}%) | {sm2['wall_seconds']:.0f} s |")
    h4_2d_20mm = next(r[3] for r in res if abs(r[0] - 0.02) < 1e-12)
    base10 = next(r for r in res if abs(r[0] - 0.01) < 1e-12)  # the variants' resolution
    h4_mdbc, mdbc = spheric_mdbc(args, d, early, arrivals, h4_max, h4_2d_20mm, measured_peaks[:4])
    # The 3D case at finer dx (cases.SPHERIC_3D_FINE_DX), cited in each missed target's row; the
    # finest run under 30 minutes is what the budget holds.
    coarse = spheric_3d_at(args, run, d, early, arrivals, p1[0])
    finer = [spheric_3d_at(args, cases.spheric_3d_run(x), d, early, arrivals, p1[0]) for x in cases.SPHERIC_3D_FINE_DX]
    fine_dx = " and ".join(f"{f['dx']:.4g}" for f in finer)
    fine_min = " and ".join(f"{f['wall'] / 60:.0f}" for f in finer)
    at_fine = f"in 3D at dx = {fine_dx} m ({fine_min} min)"
    in_budget = [f for f in [coarse] + finer if f["wall"] < 1800]
    budget_dx = in_budget[-1]["dx"] if in_budget else dx

    def in_3d(values, unit, ref_value, digits):
        """The finer 3D runs' values with their errors against ref_value, e.g. '0.380 and 0.385 s
        (+6 and +8%) in 3D at dx = 0.01789 and 0.0161 m (19 and 35 min)'."""
        vals = " and ".join(f"{v:.{digits}f}" for v in values)
        errs = " and ".join(f"{100 * (v - ref_value) / ref_value:+.0f}" for v in values)
        return f"{vals} {unit} ({errs}%) {at_fine}"
    scene_layers = math.floor(SPHERIC_H / dx + 1e-9)  # the scene's column: the whole layers within 0.55 m
    arr_ok = all(abs(e) <= 0.05 for _, _, e in arrivals.values())
    # Where a target is missed: the best number the section reaches, and what limits it.
    finest = res[-1]
    origin, (t_marin, t_classic_lo, t_classic_hi) = spheric_time_origin(args, arrivals, [r[1][0] for r in res])
    late_start = (f"the MARIN water reads wet at H3 at {t_marin:.2f} t sqrt(g/H), where every classic collapse's "
                  f"data reach as far at {t_classic_lo:.2f}-{t_classic_hi:.2f} (below, 'When did the MARIN water "
                  "start?'): a column let go at t = 0 does not, and the data do not document their time origin; "
                  "not shifted")
    limits = {
        "H3": in_3d([f["arr"]["H3"] for f in finer], "s", arrivals["H3"][0], 3)
              + f", {finest[1][0]:.3f} s ({100 * (finest[1][0] - arrivals['H3'][0]) / arrivals['H3'][0]:+.0f}%) in the 2D "
              f"section at {finest[0] * 1000:g} mm; no wall model, viscosity or sound speed moves it by more than "
              f"{max(abs(var[v][0] - base10[1][0]) for v in ('mdbc', 'alpha0', 'c40')):.3f} s: " + late_start,
        "H2": in_3d([f["arr"]["H2"] for f in finer], "s", arrivals["H2"][0], 3)
              + f", {finest[1][1]:.3f} s ({100 * (finest[1][1] - arrivals['H2'][0]) / arrivals['H2'][0]:+.0f}%) in the 2D "
              f"section at {finest[0] * 1000:g} mm, the lattice's late start shrinking with dx (H4's fall lags "
              f"{1000 * finest[4]:.0f} ms there, {1000 * lag3:.0f} ms in 3D); the rest as at H3",
    }
    # H1 stands behind the box, where a splash can read 1 cm ahead of the wave: said in its row.
    if coarse["held"] - coarse["held_e"] > 0.05 * coarse["held_e"]:
        limits["H1"] = (f"the first {SPHERIC_WET * 100:.0f} cm is a splash ahead of the wave: the level stays "
                        f"wet for {SPHERIC_HELD:g} s only from {coarse['held']:.3f} s "
                        f"({100 * (coarse['held'] - coarse['held_e']) / coarse['held_e']:+.1f}%; measured "
                        f"{coarse['held_e']:.3f} s)")
    # A target met at the scene's dx but not at a finer one says so in the last column too.
    for n, (te, _, e) in arrivals.items():
        if abs(e) <= 0.05 < max(abs(f["arr"][n] - te) / te for f in finer):
            limits[n] = "; ".join(x for x in (limits.get(n), "at the finer dx "
                                              + in_3d([f["arr"][n] for f in finer], "s", te, 3)) if x)
    rows = [f"| arrival at {n} (level {SPHERIC_WET * 100:.0f} cm) within 5% | measured {te:.3f} s, SPH {ts:.3f} s "
            f"({100 * e:+.1f}%) | {'yes' if abs(e) <= 0.05 else 'no'} | {limits.get(n, '')} |"
            for n, (te, ts, e) in arrivals.items()]
    h4_fine = " and ".join(f"{100 * f['h4']:.1f}" for f in finer)
    h4_limit = (f"{100 * h4_mdbc:.1f}% with mDBC walls, which lose H1 (below); {h4_fine}% {at_fine}, whose "
                f"columns are deeper than the scene's (below); {100 * finest[3]:.1f}% in the 2D "
                f"section at {finest[0] * 1000:g} mm: DBC's floor holds moving water further off it, and the "
                f"30-minute budget holds the 3D case at dx >= {budget_dx:.4g} m")
    rows.append(f"| H4 level within 10% over the first 2 s | largest {100 * h4_max:.1f}%, rms {100 * h4_rms:.1f}% "
                f"| {'yes' if h4_max <= 0.10 else 'no'} | {h4_limit if h4_max > 0.10 else ''} |")
    p1_limit = (in_3d([f["p1"] for f in finer], "Pa", p1[0], 0) + ", "
                f"{finest[2]:.0f} Pa ({100 * (finest[2] - p1[0]) / p1[0]:+.0f}%) in the 2D section at "
                f"{finest[0] * 1000:g} mm, falling with dx; the 3D face's mean {face_s[0]:.0f} Pa against the "
                f"measured P1-P4's {face_e[0]:.0f} Pa ({100 * (face_s[0] - face_e[0]) / face_e[0]:+.0f}%). At "
                f"dx = {dx:g} m the front meets the box as a block whose weakly compressible water hammer (rho c0 |u|) rings "
                f"through the {SPHERIC_FILTER * 1000:.0f} ms average (twice c0 in the section: "
                f"{100 * (var['c40'][2] - base10[2]) / base10[2]:+.0f}%); the budget holds the 3D case at dx >= "
                f"{budget_dx:.4g} m")
    rows.append(f"| first peak of P1 within 25% ({SPHERIC_FILTER * 1000:.0f} ms average on both) | measured "
                f"{p1[0]:.0f} Pa at {p1[3]:.3f} s, SPH {p1[1]:.0f} Pa at {p1[4]:.3f} s ({100 * p1[2]:+.0f}%) | "
                f"{'yes' if abs(p1[2]) <= 0.25 else 'no'} | {p1_limit if abs(p1[2]) > 0.25 else ''} |")
    rows.append(f"| runs in under 30 minutes on 2 cores | {sm['fluid_particles']:,} fluid + "
                f"{sm['wall_particles']:,} wall particles, {sm['steps']} steps to {sm['t']:.2f} s in "
                f"{sm['wall_seconds'] / 60:.1f} min on {sm['threads']} threads | "
                f"{'yes' if sm['wall_seconds'] < 1800 and sm['threads'] <= 2 else 'no'} | |")
    md += [
        SPHERIC_HEADING,
        "",
        "configs/spheric_test2.yaml: the MARIN dam break of Kleefsman et al. (2005), SPHERIC benchmark test 2 "
        "(../shared/reference/spheric_test2_kleefsman_2005.csv, measured at 1 kHz; its header gives the "
        "geometry): 0.55 m of water in the last 1.228 m of a 3.22 m x 1 m tank, released at once against a "
        "0.161 m x 0.403 m x 0.161 m box. The scene's header says where each gauge and sensor stands and what "
        f"the scene approximates. Resolution dx = {dx:g} m, the recommended scheme; "
        f"{sm['fluid_particles']:,} fluid and "
        f"{sm['wall_particles']:,} wall particles, {sm['steps']} steps to t = {sm['t']:.2f} s in "
        f"{sm['wall_seconds'] / 60:.1f} minutes on {sm['threads']} threads "
        f"({sm['particle_steps_per_second'] / 1e6:.2f} M particle-steps/s).",
        "",
        "Gauges (measurements.gauges) read the fluid volume per unit area on a vertical line through them, "
        "smoothed over the kernel support across it (docs/scenes.md); a gauge is wet from the first time it "
        f"reads {SPHERIC_WET * 100:.0f} cm, measured and computed alike. Pressures: the probes' Shepard "
        f"interpolation h off the box's faces; both the measured and computed signals are averaged over "
        f"{SPHERIC_FILTER * 1000:.0f} ms (the computed series is written every 0.1 ms, about every step, so "
        "its average is not an aliased one); the table also gives the raw peaks.",
        "",
        "| target | result | met | where missed: the best reached, and what limits it |",
        "|---|---|---|---|",
    ] + rows + [
        "",
        f"![SPHERIC heights]({png_h})",
        "",
        f"![SPHERIC pressures]({png_p})",
        "",
        f"| sensor | measured first peak: t (s) | p (Pa), {SPHERIC_FILTER * 1000:.0f} ms | SPH: t (s) | p (Pa) | "
        "measured raw peak (Pa) | SPH raw peak (Pa) |",
        "|---|---|---|---|---|---|---|",
    ] + p_rows + [
        "",
        "**The centre-line section in 2D at three resolutions** (configs/spheric_test2_2d.yaml; in 2D the box "
        "spans the tank, so only the reservoir, the run-up to the box and the first impact compare): "
        f"arrivals at H3 and H2 ({SPHERIC_WET * 100:.0f} cm), H4's largest error over the first 2 s, and P1's "
        f"first peak ({SPHERIC_FILTER * 1000:.0f} ms average), against the measured values above.",
        "",
        "| dx | fluid particles | H3 arrival (s) | H2 arrival (s) | H4, largest error | H4's fall, lag | P1 first peak "
        "| wall time |",
        "|---|---|---|---|---|---|---|---|",
    ] + res_rows + [
        "",
        "The same section at dx = 10 mm with one change each, arrivals at H3 and H2 and P1's first peak: "
        + "; ".join(f"{label} {var[v][0]:.3f} and {var[v][1]:.3f} s, {var[v][2]:.0f} Pa"
                    for v, _, label in cases.SPHERIC_2D_VARIANTS)
        + f" (the scene's {base10[1][0]:.3f} and {base10[1][1]:.3f} s, {base10[2]:.0f} Pa). At this resolution the "
        f"first peak is not a settled number: every change of the scheme moves it by "
        f"{100 * min(abs(var[v][2] - base10[2]) for v, _, _ in cases.SPHERIC_2D_VARIANTS) / base10[2]:.0f} to "
        f"{100 * max(abs(var[v][2] - base10[2]) for v, _, _ in cases.SPHERIC_2D_VARIANTS) / base10[2]:.0f}%, "
        f"against {100 * abs(res[-1][2] - base10[2]) / base10[2]:.0f}% from dx = {base10[0] * 1000:g} to "
        f"{res[-1][0] * 1000:g} mm.",
        "",
        f"What it says. The arrivals at H3 do not move with resolution: from dx = {res[0][0] * 1000:g} to "
        f"{res[-1][0] * 1000:g} mm the 2D section reaches H3 at {res[0][1][0]:.3f} and {res[-1][1][0]:.3f} s, "
        f"and the 3D case at {arrivals['H3'][1]:.3f} s, against the measured {arrivals['H3'][0]:.3f} s; no wall "
        f"model, viscosity or sound speed above moves it by more than "
        f"{max(abs(var[v][0] - base10[1][0]) for v in ('mdbc', 'alpha0', 'c40')):.3f} s, and a lifted gate "
        "delays it further. What moves with resolution is the reservoir's start. H4's fall from its own "
        f"starting level over {SPHERIC_DRAWDOWN[0]:g}-{SPHERIC_DRAWDOWN[1]:g} s (the reservoir draining, "
        "before the wave reflected from the far wall is back; the 3D case's gauge starts "
        f"{100 * abs(measured_h4_start(d) - s['h_H4'][0]):.1f} cm "
        f"{'below' if s['h_H4'][0] < measured_h4_start(d) else 'above'} the measured level, the "
        "lattice column's depth, so the fall is compared, not the level) lags the measured fall by "
        + ", ".join(f"{1000 * r[4]:.0f}" for r in res) + " ms at "
        + ", ".join(f"{r[0] * 1000:g}" for r in res) + f" mm in the section (column 'H4's fall, lag') and "
        f"{1000 * lag3:.0f} ms in the 3D case (rms misfit {1000 * rms3:.1f} mm), while the front reaches H3 "
        + ", ".join(f"{1000 * (r[1][0] - arrivals['H3'][0]):.0f}" for r in res) + " ms late in the section. "
        f"At {res[0][0] * 1000:g} mm the whole column starts about as late as the front is at H3; at "
        f"{res[-1][0] * 1000:g} mm the column's lag is {1000 * res[-1][4]:.0f} ms and the front's at H3 still "
        f"{1000 * (res[-1][1][0] - arrivals['H3'][0]):.0f} ms, and by H2 the front is back to the column's lag "
        f"({1000 * (res[-1][1][1] - arrivals['H2'][0]):.0f} ms). Two things hold the arrivals back, then: a "
        "lattice that starts the collapse late (its share falls with dx), and a tip that runs the first 0.5 m "
        "slower than the experiment's at every resolution here and then faster, to H2: the instant release "
        "on a dry floor of the model, against an experiment whose door and floor the data do not describe. "
        "The H1 delay follows from both. The first impact's peak falls "
        f"with resolution, {res[0][2]:.0f} to {res[-1][2]:.0f} Pa in the 2D section against the measured "
        f"{p1[0]:.0f} Pa: at 2 cm the front meets the box as a coherent block whose weakly compressible "
        "water hammer (rho c0 |u|) outlasts the 5 ms average; the 3D case at that dx overshoots likewise. "
        f"There, from the first contact (P1 above 1 kPa at {contact:.3f} s), P1 rings with a period of "
        f"{1000 * ring_period:.1f} ms and an rms of {ring_rms:.0f} Pa over 40 ms (the strongest period of its "
        f"spectrum there), a quarter wave over {ring_period * c0 / 4:.2f} m at c0 = {c0:.0f} m/s "
        "(the box is 0.161 m high): the weakly compressible water ringing against the box, whose half "
        f"periods a {SPHERIC_FILTER * 1000:.0f} ms average does not cancel. The face as a whole rings less "
        f"(rms {face_rms:.0f} Pa over the same 40 ms): the fluid's force on the box over the upstream face's "
        f"area peaks at {face_s[0]:.0f} Pa ({SPHERIC_FILTER * 1000:.0f} ms average, at {face_s[1]:.3f} s), "
        f"against {face_e[0]:.0f} Pa for the mean of the measured P1-P4 (at {face_e[1]:.3f} s; "
        f"{100 * (face_s[0] - face_e[0]) / face_e[0]:+.0f}%), a mean that takes the face as uniform across "
        "its width. "
        f"H4's largest error (late in the 2 s, where the level is lowest) falls too, {100 * res[0][3]:.1f}% to "
        f"{100 * res[-1][3]:.1f}% in the 2D section.",
        "",
        f"**The 3D case at {['one', 'two', 'three', 'four'][len(finer)]} resolutions**: the scene at dx = {dx:g} m, and at dx = "
        + " and ".join(f"3.22 m / {3.22 / f['dx']:.0f} = {f['dx']:.4g} m" for f in finer)
        + " (apps/validate/cases.py, spheric_3d_sets): below 0.02 m the first dx on which the tank's length and "
        "the box's length and height are whole numbers of dx, and the next, where the box's width fits too. "
        "Their columns are "
        + " and ".join(f"{cases.spheric_cells(SPHERIC_H, f['dx'])} layers deep "
                       f"({cases.spheric_cells(SPHERIC_H, f['dx']) * f['dx']:.4f} m)" for f in finer)
        + f", the scene's {scene_layers} layers ({scene_layers * dx:.2f} m); the measured H4 starts at "
        f"{measured_h4_start(d):.4f} m. Their boxes are "
        + " and ".join(f"{cases.spheric_cells(0.403, f['dx'])} rows wide "
                       f"({1000 * (cases.spheric_cells(0.403, f['dx']) * f['dx'] - 0.403):+.1f} mm)" for f in finer)
        + f". Arrivals ({SPHERIC_WET * 100:.0f} cm; at H1 also the time from which the gauge stays wet for "
        f"{SPHERIC_HELD:g} s, the wave's arrival where a splash reads {SPHERIC_WET * 100:.0f} cm first), H4's largest "
        f"error over the first 2 s and P1's first peak ({SPHERIC_FILTER * 1000:.0f} ms average) against the measured:",
        "",
        "| dx | particles (fluid + wall) | H3 arrival (s) | H2 arrival (s) | H1 arrival (s) | H1 wet for "
        f"{SPHERIC_HELD:g} s from (s) | H4, largest error | P1 first peak | wall time (2 threads) |",
        "|---|---|---|---|---|---|---|---|---|",
    ] + [f["row"] for f in [coarse] + finer] + [
        "",
        spheric_3d_trend([coarse] + finer, arrivals, p1[0]),
        "",
        f"At 1 cm the 3D case would take about {(dx / 0.01) ** 4:.0f} times as long as at {dx:g} m.",
        "",
        *origin,
        "",
        mdbc,
        "",
        "The flow at t = 0.4 s (the front nears the box) and 1.0 s (it has passed the box, hit the wall behind it and "
        "runs back); "
        "the frames are in the run's particles.pvd, which ParaView opens:",
        "",
        f"![SPHERIC t = 0.4 s]({pics[0]})",
        "",
        f"![SPHERIC t = 1.0 s]({pics[1]})",
        "",
    ]
    return arr_ok


def replace_section(path, heading, lines, before):
    """Writes `lines` in place of the section `heading` of the markdown file (up to the next
    '## '), or inserts it before the section `before` if it is not there yet."""
    with open(path) as f:
        text = f.read().split("\n")
    new = lines if lines[-1] == "" else lines + [""]
    if heading in text:
        i = text.index(heading)
        j = next((k for k in range(i + 1, len(text)) if text[k].startswith("## ")), len(text))
        text = text[:i] + new + text[j:]
    else:
        i = next(k for k, line in enumerate(text) if line.startswith(before))
        text = text[:i] + new + text[i:]
    with open(path, "w") as f:
        f.write("\n".join(text))


def resolved_number(args, run, key, prefix=""):
    """A number the run used, from its scene.resolved.yaml: the first line `prefix + key: value`."""
    with open(os.path.join(args.results, run, "scene.resolved.yaml")) as f:
        for line in f:
            if line.startswith(f"{prefix}{key}:"):
                return float(line.split(":", 1)[1])
    raise SystemExit(f"validate: no {key} in {run}/scene.resolved.yaml")


def gauge_foot(args, run, name):
    """The foot (m) of the run's gauge `name`, from its scene.resolved.yaml (a `- name: NAME`
    line of measurements.gauges, then its `position: [x, y, z]`)."""
    with open(os.path.join(args.results, run, "scene.resolved.yaml")) as f:
        lines = f.read().split("\n")
    for i, line in enumerate(lines):
        if line.strip() == f"- name: {name}" and i + 1 < len(lines) and "position:" in lines[i + 1]:
            return [float(v) for v in lines[i + 1].split("[", 1)[1].rstrip("]").split(",")]
    raise SystemExit(f"validate: no gauge {name} in {run}/scene.resolved.yaml")


def scene_dx(args, run):
    """The particle spacing dx (m) the run used."""
    return resolved_number(args, run, "dx")


def scene_c0(args, run):
    """The sound speed c0 (m/s) the run used (fluid.c0, as resolved from c0_coefficient)."""
    return resolved_number(args, run, "c0", prefix="  ")


def sensor2_impact(args, run, d):
    """Sensor 2's first impact in `run` against the measured curves `d` (p in rho g H)."""
    H = cases.LOBOVSKY_H
    s = series(args, run)
    tstar = s["t"] * math.sqrt(G / H)
    scale = 1000 * G * H
    # A probe reports NaN while no fluid is within its support: the wall is dry, p = 0.
    filtered = {k: moving_average(s["t"], np.nan_to_num(s[f"p_{k}"]) / scale, 1e-3)
                for k in ("sensor1", "sensor2", "sensor3", "sensor4")}
    window = tstar < 3.5  # the first impact
    i = int(np.argmax(np.where(window, filtered["sensor2"], -np.inf)))
    r = {"s": s, "tstar": tstar, "filtered": filtered, "peak_t": tstar[i], "peak_p": filtered["sensor2"][i]}
    dw = d["tstar"] < 3.5
    r["med_t"] = d["tstar"][int(np.argmax(np.where(dw, d["median"], -np.inf)))]
    r["lo_peak"], r["hi_peak"] = np.max(d["p2_5"][dw]), np.max(d["p97_5"][dw])
    r["time_err"] = 100 * (r["peak_t"] - r["med_t"]) / r["med_t"]
    r["time_ok"] = abs(r["time_err"]) <= 5
    r["value_ok"] = 0.8 * r["lo_peak"] <= r["peak_p"] <= 1.2 * r["hi_peak"]
    r["wet"] = tstar[np.argmax(np.isfinite(s["p_sensor2"]))]
    r["raw_peak"] = np.nanmax(np.where(window, s["p_sensor2"], np.nan)) / scale
    r["low"] = np.min(np.where(window, filtered["sensor2"], np.inf))
    r["dx"] = scene_dx(args, run)
    r["summary"] = summary(args, run)
    return r


def lobovsky(args, md):
    H = cases.LOBOVSKY_H
    d = ref(args, "lobovsky_2014_H300_sensor2_percentiles.csv")
    studies = [sensor2_impact(args, cases.lobovsky_run(n), d) for n in cases.LOBOVSKY_RESOLUTIONS]
    r = studies[cases.LOBOVSKY_RESOLUTIONS.index(cases.LOBOVSKY_SCENE_RESOLUTION)]
    s, tstar, filtered, summ = r["s"], r["tstar"], r["filtered"], r["summary"]
    peak_t, peak_p, med_t = r["peak_t"], r["peak_p"], r["med_t"]
    lo_peak, hi_peak, time_err, time_ok, value_ok = r["lo_peak"], r["hi_peak"], r["time_err"], r["time_ok"], r["value_ok"]
    rise = d["tstar"][np.argmax(d["median"] > 0.2)]
    dx = r["dx"]

    fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(15, 4))
    ax1.fill_between(d["tstar"], d["p2_5"], d["p97_5"], color="0.8", label="experiment, 2.5-97.5%")
    ax1.plot(d["tstar"], d["median"], "k-", lw=0.8, label="experiment, median")
    for x, style in zip((x for x in studies if x is not r), ("C0-", "C2-")):
        ax1.plot(x["tstar"], x["filtered"]["sensor2"], style, lw=0.8, label=f"SPH, H/{H / x['dx']:.0f}, 1 ms filter")
    ax1.plot(tstar, filtered["sensor2"], "C3-", lw=1.2, label=f"SPH, H/{H / dx:.0f}, 1 ms filter")
    ax1.plot([peak_t], [peak_p], "C3o", ms=5)
    ax1.set_xlim(1.5, min(tstar.max(), d["tstar"].max()))
    decorate(ax1, "t sqrt(g/H)", "p / (rho g H)", "Lobovsky H = 300 mm, sensor 2 (15 mm)")
    for k, z in (("sensor1", 3), ("sensor2", 15), ("sensor3", 30), ("sensor4", 80)):
        ax2.plot(tstar, filtered[k], lw=1, label=f"{k}, {z} mm")
    ax2.set_xlim(1.5, tstar.max())
    decorate(ax2, "t sqrt(g/H)", "p / (rho g H), 1 ms filter", f"SPH, the four sensors, H/{H / dx:.0f}")
    ax3.plot(tstar, s["F_downstream_wall_x"], "C0-", lw=1, label="SPH, x component")
    ax3.axhline(0.5 * 1000 * G * H ** 2, color="k", ls=":", lw=1, label="scale: 1/2 rho g H^2")
    ax3.set_xlim(1.5, tstar.max())
    decorate(ax3, "t sqrt(g/H)", "force on the downstream wall (N per m)")
    png = savefig(fig, args, "lobovsky_sensors.png")

    def res_row(x):
        sm = x["summary"]
        return (f"| H/{H / x['dx']:.0f} ({x['dx'] * 1000:g} mm) | {sm['fluid_particles']} | {sm['steps']} | "
                f"{sm['wall_seconds']:.0f} | {x['peak_t']:.3f} ({x['time_err']:+.1f}%) | {x['peak_p']:.2f} | "
                f"{x['raw_peak']:.1f} | {x['low']:.2f} | {'yes' if x['time_ok'] and x['value_ok'] else 'no'} |")

    md += [
        "## Lobovsky et al. (2014), H = 300 mm: impact pressure",
        "",
        f"configs/lobovsky_h300.yaml, dx = H/{H / dx:.0f} = {dx * 1000:g} mm ({summ['fluid_particles']} fluid "
        f"particles), {summ['steps']} steps to t = {summ['t']:.2f} s in {summ['wall_seconds']:.0f} s on "
        f"{summ['threads']} threads. Probes h = 1.3 dx = {1.3 * dx * 1000:.1f} mm off the wall surface (the scene "
        "says why); a probe reports NaN while it has no fluid within its support, read here as p = 0 (a dry "
        "wall); the signal is averaged over the past 1 ms like a sensor.",
        "",
        f"![Lobovsky sensors]({png})",
        "",
        "| sensor 2, first impact | measured | SPH | target | met |",
        "|---|---|---|---|---|",
        f"| peak time, t sqrt(g/H) | {med_t:.3f} (median) | {peak_t:.3f} ({time_err:+.1f}%) | within 5% | "
        f"{'yes' if time_ok else 'no'} |",
        f"| peak p / (rho g H) | {lo_peak:.2f} (2.5%) to {hi_peak:.2f} (97.5%) | {peak_p:.2f} | "
        f"{0.8 * lo_peak:.2f} to {1.2 * hi_peak:.2f} | {'yes' if value_ok else 'no'} |",
        "",
        f"The first impact at {len(studies)} resolutions (the same scene, apps/validate/cases.py lobovsky_sets()); "
        "peaks of the 1 ms average, and the largest unfiltered probe reading:",
        "",
        "| resolution | fluid particles | steps | wall time (s) | peak time, t sqrt(g/H) | peak p / (rho g H) | "
        "unfiltered maximum | lowest p / (rho g H) | both targets |",
        "|---|---|---|---|---|---|---|---|---|",
    ] + [res_row(x) for x in studies] + [
        "",
        f"The fluid reaches the probe (first fluid within its support) at t sqrt(g/H) = {r['wet']:.3f}; the "
        f"measured median first exceeds 0.2 rho g H at {rise:.3f}: the arrival agrees within "
        f"{100 * abs(r['wet'] - rise) / rise:.1f}% although the scene releases the column at once and the "
        "experiment lifted a gate. The first contact of the thin tip with the wall is a water hammer (its scale "
        f"is rho c0 u, with c0 = 20 sqrt(g H) = {20 * math.sqrt(G * H):.0f} m/s in the scene), brief against the "
        "1 ms average: its unfiltered maximum is "
        + ", ".join(f"{x['raw_peak']:.1f}" for x in studies) + " rho g H at "
        + ", ".join(f"H/{H / x['dx']:.0f}" for x in studies) + ", and the averaged peak "
        + ", ".join(f"{x['peak_p']:.2f}" for x in studies) + ": " + falls_with_resolution(studies) + ". The contact's tensile "
        "rebound stays at every resolution (the averaged signal's lowest value, "
        + ", ".join(f"{x['low']:.1f}" for x in studies) + " rho g H, a swing that a real sensor under an "
        "air cushion does not show); its size varies with how the tongue's first particles meet the wall. "
        "What limits it: the weakly "
        "compressible model (the spike scales with c0; the real first contact is softened by the sensors' 4.2 mm "
        f"faces and the air cushion) and the 10-minute budget, which H/{H / dx:.0f} fits on 2 cores "
        f"({summ['wall_seconds']:.0f} s here).",
        "",
    ]
    return time_ok, value_ok, time_err, peak_p


# ---- the box (thesis case 1) -------------------------------------------------------------

def box(args, md):
    tb = read_rows(os.path.join(args.reference, "thesis_box_results.csv"))
    fig, axes = plt.subplots(1, 2, figsize=(13, 4), sharey=True)
    rows = []
    walls = (("", "walls every step (the scene)"), ("_w15", "walls every 15th step (SPHysics)"))
    for ax, (suffix, wall_label) in zip(axes, walls):
        for run, filt, color in (("box_shepard", "shepard", "C0"), ("box_mls", "mls", "C3")):
            s = series(args, run + suffix)
            ax.plot(s["t"], s["mean_pressure_all"], "-", color=color, lw=1, label=f"SPH, {filt}, all particles")
            ax.plot(s["t"], s["mean_pressure_fluid"], ":", color=color, lw=1, label=f"SPH, {filt}, fluid")
            pts = [r for r in tb if r["quantity"] == "mean_pressure_Pa" and r["filter"] == filt]
            ax.plot([float(r["t_s"]) for r in pts], [float(r["value"]) for r in pts], "s", color=color, ms=6,
                    mfc="none", label=f"thesis, {filt}")
            for r in pts:
                t, v = float(r["t_s"]), float(r["value"])
                ours = np.interp(t, s["t"], s["mean_pressure_all"])
                rows.append(f"| {wall_label} | {filt} | {t:g} | {v:.1f} | {ours:.1f} | {100 * (ours - v) / v:+.1f}% |")
        decorate(ax, "t (s)", "mean pressure (Pa)", f"mean pressure, alpha = 0.3, {wall_label}", 7 if ax is axes[0] else None)
    png = savefig(fig, args, "box_mean_pressure.png")

    # Arrival at the right wall: the front within h of the wall surface (the fluid stands
    # about h off dynamic boundary particles, so it never reaches the surface itself).
    wall_surface, h = 3.99 - 0.0075, 0.03903
    arr_rows = []
    for alpha, a_run in ((0.3, "box_mls"), (0.0, "box_mls_a0")):
        th = [float(r["value"]) for r in tb if r["quantity"] == "wall_arrival_s" and float(r["alpha"]) == alpha]
        ours = [first_time(series(args, a_run + sfx)["t"], series(args, a_run + sfx)["front"], wall_surface - h)
                for sfx, _ in walls]
        arr_rows.append(f"| {alpha:g} | {th[0]:.2f} | {ours[0]:.3f} | {ours[1]:.3f} |")

    figs = []
    for field, label, unit in (("pressure", "pressure", "Pa"), ("velocity", "speed", "m/s")):
        fig, axes = plt.subplots(2, 3, figsize=(13, 8.2), sharex=True, sharey=True)
        for row, (run, title) in enumerate((("box_mls", "alpha = 0.3"), ("box_mls_a0", "alpha = 0"))):
            for col, t in enumerate(cases.BOX_TIMES):
                t_f, path = frame_near(os.path.join(args.results, run), t)
                f = read_vtu(path)
                x, z = f["Points"][:, 0], f["Points"][:, 2]
                val = f[field] if field == "pressure" else np.linalg.norm(f[field], axis=1)
                fluid = f["kind"] == 0
                ax = axes[row, col]
                ax.scatter(x[~fluid], z[~fluid], s=0.5, c="0.5")
                sc = ax.scatter(x[fluid], z[fluid], s=1.5, c=val[fluid], cmap="viridis",
                                vmin=0, vmax=(2.2e4 if field == "pressure" else 7.0))
                surf = os.path.join(args.results, run, "surface", f"surface_{t:.4f}.csv")
                if os.path.exists(surf):  # the free-surface particles the run detected
                    sf = read_csv(surf)
                    ax.plot(sf["x"], sf["z"], "r.", ms=1.2)
                ax.set_title(f"{title}, t = {t_f:.2f} s", fontsize=9)
                ax.set_aspect("equal")
                if row == 1:
                    ax.set_xlabel("x (m)")
                if col == 0:
                    ax.set_ylabel("z (m)")
        fig.colorbar(sc, ax=axes, shrink=0.8, label=f"{label} ({unit})")
        figs.append(savefig(fig, args, f"box_{label}.png"))
    md += [
        "## The thesis' box case (case 1)",
        "",
        "configs/dambreak_box.yaml to t = 3.1 s (SPHysics' Case1 as the thesis ran it), with MLS or Shepard "
        "every 30 steps and alpha = 0.3 or 0, the walls' density integrated every step (the scene) or every "
        "15th step as SPHysics does. Mean pressure over all particles (walls included), the thesis' "
        "definition:",
        "",
        f"![mean pressure]({png})",
        "",
        "| walls | filter | t (s) | thesis (Pa) | ours (Pa) | difference |",
        "|---|---|---|---|---|---|",
    ] + rows + [
        "",
        "Integrated every step, the dynamic boundary particles of the floor compress under the flow (its inner "
        "row carries several times the hydrostatic pressure after 1 s), and the mean over all particles, which "
        "counts them, comes out far above the thesis' after the impact while the fluid's own mean stays close. "
        "Every 15th step, as SPHysics, the walls respond 15 times more slowly: the mean pressures match the "
        "thesis, but the walls hold less tightly, and fluid particles slip past the inner wall rows (the "
        "scene keeps the tight walls; test_dambreak_box checks that no particle crosses them).",
        "",
        "Arrival at the right wall (our front within h = 0.039 m of the wall surface at x = 3.9825 m):",
        "",
        "| alpha | thesis (s) | ours, walls every step (s) | ours, every 15th (s) |",
        "|---|---|---|---|",
    ] + arr_rows + [
        "",
        "Pressure and speed at the thesis' times, with and without artificial viscosity; red dots: the "
        "free-surface particles the run wrote (`measurements.surface_times`):",
        "",
        f"![pressure]({figs[0]})",
        "",
        f"![speed]({figs[1]})",
        "",
    ]


# ---- resolution study ------------------------------------------------------------------------

def resolution(args, md):
    L = cases.KO_L
    tscale = (2 * G / L) ** 0.5
    d = ref(args, "koshizuka_oka_1996_front.csv")
    T = np.linspace(0.4, d["T"].max(), 200)
    curves, rows = {}, []
    fig, ax = plt.subplots(figsize=(6, 4))
    for n in cases.KO_RESOLUTIONS:
        run = "koshizuka_oka" if n == 50 else f"koshizuka_oka_L{n}"
        s, summ = series(args, run), summary(args, run)
        curves[n] = np.interp(T / tscale, s["t"], s["front_joined"] / L)
        err = np.interp(d["T"] / tscale, s["t"], s["front_joined"] / L) / d["Z"] - 1
        rows.append((n, summ["fluid_particles"], summ["wall_seconds"], 100 * np.max(np.abs(err))))
        ax.plot(T, curves[n], "-", lw=1, label=f"SPH, L/dx = {n}")
    ax.plot(d["T"], d["Z"], "ko", ms=4, label="Koshizuka & Oka")
    decorate(ax, "T = t sqrt(2g/L)", "Z = x_front / L")
    png = savefig(fig, args, "resolution.png")
    n0, n1, n2 = cases.KO_RESOLUTIONS
    d01 = np.sqrt(np.mean((curves[n1] - curves[n0]) ** 2))
    d12 = np.sqrt(np.mean((curves[n2] - curves[n1]) ** 2))
    order = math.log(d01 / d12) / math.log(n1 / n0) if d12 > 0 else math.inf
    md += [
        "## Resolution study (Koshizuka & Oka)",
        "",
        "The same scene at three resolutions. Convergence to itself: the rms difference of the joined front "
        "Z(T) between successive resolutions over 0.4 <= T <= 3.1; separately, the error against the data.",
        "",
        f"![resolution]({png})",
        "",
        "| L/dx | fluid particles | wall time (s) | worst error vs data |",
        "|---|---|---|---|",
    ] + [f"| {n} | {p} | {w:.0f} | {e:.1f}% |" for n, p, w, e in rows] + [
        "",
        f"rms |Z({n1}) - Z({n0})| = {d01:.4f}, rms |Z({n2}) - Z({n1})| = {d12:.4f}: the differences shrink "
        f"with an observed order {order:.2f}: the simulation converges to itself. "
        + ("Refining does not bring it closer to the data (the worst error grows from "
           f"{rows[0][3]:.1f}% to {rows[-1][3]:.1f}%): the difference from the experiment is not a resolution "
           "error but the model's release at once against the experiment's plate, and the physics the model "
           "leaves out (air, the boundary layer's growth)." if rows[-1][3] >= rows[1][3] else
           "Refining also brings it closer to the data."),
        "",
    ]
    return order, [r[3] for r in rows], [r[0] for r in rows]


# ---- the report ------------------------------------------------------------------------------

def fronts_best(fr, res_worst, res_n):
    """The Targets table's last cell for the fronts: the best number reached and what limits it."""
    still = [k for k, v in fr["delayed"].items() if v > 10]
    late = {label: later for label, _, later in fr["halves"]}
    text = (f"with one release delay fitted to both Martin & Moyce sets ({1000 * fr['delay']:.1f} ms): worst "
            + ", ".join(f"{v:.1f}%" for v in fr["delayed"].values()))
    if still:
        text += ("; " + ", ".join(f"{k} still misses (its record's second half is {late[k]:+.1f}% ahead, "
                                  "which no delay at the release mends)" for k in still))
    return (text + ". The worst errors sit early in the records, where the experiments' diaphragm or plate "
            "still held the column that the model releases at once; refining moves the front away from the "
            "data, not toward it (Koshizuka & Oka worst "
            + ", ".join(f"{w:.1f}%" for w in res_worst) + " at L/" + ", ".join(f"{n}" for n in res_n)
            + f"). alpha = {fr['alpha_max']:g} gives worst "
            f"{min(fr['alpha_worst'].values()):.1f}-{max(fr['alpha_worst'].values()):.1f}% "
            f"({sum(v > 10 for v in fr['alpha_worst'].values())} of {len(fr['alpha_worst'])} sets still over 10%) "
            "through a numerical friction that scales with h, not a model of the floor: not used")


def data_spread(args):
    """The largest relative difference between the 2:1 columns' data sets, Koshizuka & Oka
    against each Martin & Moyce 2:1 set at K&O's times within that set's record (the same
    aspect ratio and the same T = t sqrt(2g/a))."""
    ko = ref(args, "koshizuka_oka_1996_front.csv")
    out = 0.0
    for refname in ("martin_moyce_1952_2to1.csv", "martin_moyce_1952_2to1_fig3_digitized.csv"):
        mm = ref(args, refname)
        on = (ko["T"] >= mm["T"].min()) & (ko["T"] <= mm["T"].max())
        z = np.interp(ko["T"][on], mm["T"], mm["Z"])
        out = max(out, float(np.max(np.abs(ko["Z"][on] - z) / z)))
    return out


def thesis_best(th, spread):
    """The Targets table's last cell for the thesis' tables; spread: data_spread()."""
    if not th["missed"]:
        return ""
    its = [abs(e_th) for *_, e_th, _ in th["missed"]]
    g1 = [m for m in th["missed"] if m[0] == "cruchaga_g1" and abs(m[2] - 0.2) < 1e-9]
    text = ("larger at " + "; ".join(f"{c} t = {t:g} s, alpha {a:g} (ours {e:+.1f}%, its {e_th:+.1f}%)"
                                     for c, a, t, _, e_th, e in th["missed"])
            + f". At those times 2D-SPHysics' error is {min(its):.1f}-{max(its):.1f}%, inside the experiments' "
            f"own spread (Koshizuka & Oka's 2:1 column and Martin & Moyce's differ by up to {100 * spread:.0f}%)")
    if g1:
        text += (f"; at cruchaga_g1, 0.2 s the thesis' experiment ({g1[0][3]:g} cm) is behind Martin & Moyce's square "
                 f"column scaled to it ({th['g1_scaled'][1]:.1f} cm), which our front follows")
    return text


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--sph", default=os.path.join(ROOT, "build", "apps", "sph", "sph"))
    p.add_argument("--results", default=os.path.join(ROOT, "results", "validation"))
    p.add_argument("--docs", default=os.path.join(ROOT, "docs"))
    p.add_argument("--reference", default=os.path.join(ROOT, "..", "shared", "reference"))
    p.add_argument("--reuse", action="store_true", help="keep completed runs of the same scene and overrides")
    p.add_argument("--section", choices=["gate", "spheric"],
                   help="run only the runs of one section and rewrite only it in docs/validation.md")
    p.add_argument("--keep-section", choices=["spheric"],
                   help="run every run but that section's own (SPHERIC: 75 min of 3D runs), and keep its text and its "
                        "rows of the runs table from docs/validation.md as they are")
    args = p.parse_args()
    args.results = os.path.abspath(args.results)
    if not os.path.isdir(args.reference):
        raise SystemExit(f"validate: no reference data at {args.reference} (--reference DIR)")
    os.makedirs(os.path.join(args.docs, "validation"), exist_ok=True)
    print(f"validate: runs into {args.results}", flush=True)
    start = time.time()
    if args.section:  # one section: its runs, and only its text in docs/validation.md
        runs, write, heading = {"gate": (cases.GATE_RUNS, gate, GATE_HEADING),
                                "spheric": (cases.SPHERIC_RUNS, spheric, SPHERIC_HEADING)}[args.section]
        for run in cases.RUNS:
            if run.name in runs:
                run_case(run, args)
        md = []
        write(args, md)
        replace_section(os.path.join(args.docs, "validation.md"), heading, md, "## The thesis' box case")
        print(f"validate: rewrote the {args.section} section of {os.path.join(args.docs, 'validation.md')}")
        return
    kept, kept_rows = [], {}
    if args.keep_section:  # that section's text and table rows as docs/validation.md has them
        with open(os.path.join(args.docs, "validation.md")) as f:
            old = f.read().split("\n")
        i = old.index(SPHERIC_HEADING)
        j = next(k for k in range(i + 1, len(old)) if old[k].startswith("## "))
        kept = old[i:j]
        for line in old:
            for run in cases.RUNS:
                if run.name.startswith("spheric_test2") and line.startswith(f"| {run.name} |"):
                    kept_rows[run.name] = line
    for run in cases.RUNS:
        if run.name not in kept_rows:
            run_case(run, args)
    head = [
        "# Validation",
        "",
        "Written by `apps/validate/validate.py` (README: the validation command) from the runs it makes; "
        "every number below is measured by that command, nothing is typed in. Data: ../shared/reference "
        "(its README gives each file's source). Figures: data as markers, simulation as lines.",
        "",
        "**The recommended scheme** (configs/martin_moyce_*.yaml, koshizuka_oka.yaml, cruchaga_g*.yaml, "
        "lobovsky_h300*.yaml, spheric_test2*.yaml): Wendland kernel, h = 1.3 dx on a square lattice, Tait (gamma 7), "
        "c0 = 20 sqrt(g H), continuity with Fourtakas density diffusion (delta 0.1), artificial viscosity "
        "alpha = 0.02, dynamic boundary particles (two rows) with the log-law wall friction (plugins/friction), "
        "Verlet with an Euler step every 20 (with delta = 0.1, every 60 fails and 40 is the last that held: docs/sweeps.md), CFL 0.2; "
        "no density filter. The same settings in every case; the thesis' tables run with the thesis' alpha. "
        "Recommended resolutions: the column width over 40 to 50 (Martin & Moyce a/40, Koshizuka & Oka "
        "L/50, Cruchaga 0.114 m/50) and H/150 for Lobovsky's impact pressures; the resolution study below "
        "gives how much the fronts still change from L/50 to L/100.",
        "",
        "In the test suite, tests/test_validation_front.cpp runs Koshizuka & Oka at L/25 (a few seconds) and "
        "checks its front against the data (8% behind to 30% ahead at that resolution); "
        "tests/test_measurements.cpp checks the probes, wall forces and free surface on a hydrostatic tank.",
        "",
    ]
    md = []
    fr = fronts(args, md)
    th = thesis_tables(args, md)
    lob = lobovsky(args, md)
    gate(args, md)
    if kept:
        md += kept
    else:
        spheric(args, md)
    box(args, md)
    order, res_worst, res_n = resolution(args, md)
    runs = ["| run | what | fluid particles | steps | wall time (s) | status |", "|---|---|---|---|---|---|"]
    for run in cases.RUNS:
        if run.name in kept_rows:
            runs.append(kept_rows[run.name])
            continue
        sm = summary(args, run.name)
        runs.append(f"| {run.name} | {run.about} | {sm['fluid_particles']} | {sm['steps']} | "
                    f"{sm['wall_seconds']:.0f} | {sm['status']} |")
    worst_front = max(fr["worst"].values())
    targets = [
        "## Targets",
        "",
        "Where a target is missed, the last column gives the best number this report reaches and what limits "
        "it (each from the section that measures it, below).",
        "",
        "| target | result | met | where missed: the best reached, and what limits it |",
        "|---|---|---|---|",
        f"| fronts within 10% of each data set over its record | worst {worst_front:.1f}% "
        f"({', '.join(f'{k}: {v:.1f}%' for k, v in fr['worst'].items())}) | "
        f"{'yes' if worst_front <= 10 else 'no'} | {fronts_best(fr, res_worst, res_n)} |",
        f"| the thesis' tables: our error no larger than its SPHysics error | {th['n']} of {th['total']} times "
        f"| {'yes' if th['n'] == th['total'] else 'no'} | {thesis_best(th, data_spread(args))} |",
        f"| Lobovsky sensor 2: peak time within 5% of the median's | {lob[2]:+.1f}% | {'yes' if lob[0] else 'no'} "
        "| |",
        f"| Lobovsky sensor 2: peak within 0.8 x 2.5% peak and 1.2 x 97.5% peak | {lob[3]:.2f} | "
        f"{'yes' if lob[1] else 'no'} | |",
        f"| resolution study converges to itself | observed order {order:.2f} | {'yes' if order > 0 else 'no'} | |",
        "",
        "SPHERIC test 2's targets (the 3D case) are in its section, with the same column.",
        "",
    ]
    total = sum(float(kept_rows[run.name].split("|")[5]) if run.name in kept_rows
                else summary(args, run.name)["wall_seconds"] for run in cases.RUNS)
    md += ["## The runs", "", f"On {os.cpu_count()} cores; the runs take {total:.0f} s in all (their wall times, "
           "below; a rerun with --reuse repeats only the runs whose scene or overrides changed).", ""] + runs + [""]
    with open(os.path.join(args.docs, "validation.md"), "w") as f:
        f.write("\n".join(head + targets + md))
    print(f"validate: wrote {os.path.join(args.docs, 'validation.md')} ({time.time() - start:.0f} s)")


if __name__ == "__main__":
    main()
