#!/usr/bin/python3
"""Reads the .vtu frames `sph run` writes (raw appended binary) into numpy arrays.

Usage as a module: read_vtu(path) -> dict of name -> array (Points: n x 3); the reader
itself is apps/validate/sphio.py, with the series and surface readers.
From the shell: read_vtu.py FRAME.vtu prints the arrays' names, shapes and ranges.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "apps", "validate"))
from sphio import read_vtu  # noqa: E402

if __name__ == "__main__":
    for name, a in read_vtu(sys.argv[1]).items():
        print(f"{name:14s} shape {a.shape} min {a.min(axis=0)} max {a.max(axis=0)}")
