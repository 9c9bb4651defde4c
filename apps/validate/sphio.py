"""Readers for what `sph run` writes: series.csv, surface CSVs, summary.json, VTU frames."""
import json
import os
import re

import numpy as np

_TYPES = {"Float64": np.float64, "Float32": np.float32, "Int32": np.int32, "Int64": np.int64, "UInt8": np.uint8}


def _lines(path):
    """The header and data lines of a CSV with '#' comment lines."""
    with open(path) as f:
        return [line.rstrip("\n") for line in f if not line.startswith("#") and line.strip()]


def read_rows(path):
    """A CSV with '#' comment lines and a header row -> list of dicts of column -> text."""
    rows = _lines(path)
    names = rows[0].split(",")
    return [dict(zip(names, r.split(","))) for r in rows[1:]]


def read_csv(path):
    """A CSV with '#' comment lines and a header row -> dict of column -> numpy array
    (numeric columns only; 'nan' reads as NaN)."""
    rows = _lines(path)
    names = rows[0].split(",")
    cells = [r.split(",") for r in rows[1:]]
    out = {}
    for k, name in enumerate(names):
        try:
            out[name] = np.array([float(c[k]) for c in cells])
        except (ValueError, IndexError):
            pass
    return out


def read_summary(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


def read_vtu(path):
    """A frame (raw appended binary) -> dict of name -> array (Points: n x 3)."""
    raw = open(path, "rb").read()
    head = raw.partition(b"<AppendedData")[0]
    start = raw.index(b"_", raw.index(b"<AppendedData")) + 1
    out = {}
    pattern = rb'<DataArray type="(\w+)" Name="(\w+)" NumberOfComponents="(\d+)" format="appended" offset="(\d+)"'
    for m in re.finditer(pattern, head):
        typ, name, comps, off = m.group(1).decode(), m.group(2).decode(), int(m.group(3)), int(m.group(4))
        pos = start + off
        nbytes = int(np.frombuffer(raw[pos:pos + 8], dtype=np.uint64)[0])
        arr = np.frombuffer(raw[pos + 8:pos + 8 + nbytes], dtype=_TYPES[typ])
        out[name] = arr.reshape(-1, comps) if comps > 1 else arr
    return out


def frames(run_dir):
    """[(t, path)] of a run's frames, from particles.pvd."""
    text = open(os.path.join(run_dir, "particles.pvd")).read()
    return [(float(t), os.path.join(run_dir, f)) for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text)]


def frame_near(run_dir, t):
    return min(frames(run_dir), key=lambda tf: abs(tf[0] - t))
