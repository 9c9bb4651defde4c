#!/usr/bin/python3
"""Particle-steps per second against particle count, from scripts/bench_scaling.sh's CSV.

    /usr/bin/python3 scripts/plot_scaling.py /tmp/sph_scaling/scaling.csv docs/performance_scaling.png

Debian's interpreter and packages (python3-numpy, python3-matplotlib): see README.md.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path: str, png_path: str) -> None:
    series: dict[tuple[str, int], list[tuple[int, float]]] = {}
    with open(csv_path) as f:
        for row in csv.reader(f):
            scene, particles, threads, rate = row[0], int(row[1]), int(row[2]), float(row[3])
            series.setdefault((scene, threads), []).append((particles, rate))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for (scene, threads), points in sorted(series.items()):
        points.sort()
        marker = "o" if "2d" in scene else "s"
        style = "-" if threads == 2 else "--"
        ax.plot([p for p, _ in points], [r for _, r in points], style, marker=marker,
                label=f"{scene}, {threads} thread{'s' if threads > 1 else ''}")
    ax.axhline(8.0, color="grey", lw=0.8, ls=":")
    ax.text(5e3, 8.1, "target: 8 M on 2 threads (2D, N = 100k)", fontsize=8, color="grey")
    ax.set_xscale("log")
    ax.set_xlabel("particles (fluid + walls)")
    ax.set_ylabel("particle-steps per second (millions)")
    ax.set_ylim(bottom=0)
    ax.set_title("WCSPH lattice dam break: Wendland, Tait, artificial viscosity, DBC, predictor-corrector")
    ax.title.set_fontsize(9)
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    print(f"wrote {png_path}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_scaling.py SCALING.csv OUT.png")
    main(sys.argv[1], sys.argv[2])
