#!/usr/bin/python3
"""Reads the .vtu frames `sph run` writes (raw appended binary) into numpy arrays.

Usage as a module: read_vtu(path) -> dict of name -> array (Points: n x 3).
From the shell: read_vtu.py FRAME.vtu prints the arrays' names, shapes and ranges.
"""
import re
import sys

import numpy as np

_TYPES = {"Float64": np.float64, "Float32": np.float32, "Int32": np.int32, "Int64": np.int64, "UInt8": np.uint8}


def read_vtu(path):
    raw = open(path, "rb").read()
    head, _, _ = raw.partition(b"<AppendedData")
    start = raw.index(b"_", raw.index(b"<AppendedData")) + 1
    out = {}
    for m in re.finditer(rb'<DataArray type="(\w+)" Name="(\w+)" NumberOfComponents="(\d+)" format="appended" offset="(\d+)"', head):
        typ, name, comps, off = m.group(1).decode(), m.group(2).decode(), int(m.group(3)), int(m.group(4))
        pos = start + off
        nbytes = int(np.frombuffer(raw[pos:pos + 8], dtype=np.uint64)[0])
        arr = np.frombuffer(raw[pos + 8:pos + 8 + nbytes], dtype=_TYPES[typ])
        out[name] = arr.reshape(-1, comps) if comps > 1 else arr
    return out


if __name__ == "__main__":
    for name, a in read_vtu(sys.argv[1]).items():
        print(f"{name:14s} shape {a.shape} min {a.min(axis=0)} max {a.max(axis=0)}")
