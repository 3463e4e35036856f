"""Shared fixtures: the repository root and the command line built from it.

The tests compare every call of the Python package with what the release binary of the same
checkout (``target/release/rheodyn``, built here with ``cargo build --release`` when it is
missing; ``RHEODYN_BIN`` overrides) writes for the same case and options.
"""

import csv
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "cases"


@pytest.fixture(scope="session")
def rheodyn_bin():
    given = os.environ.get("RHEODYN_BIN")
    if given:
        return Path(given)
    exe = ROOT / "target" / "release" / "rheodyn"
    if not exe.exists():
        subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    return exe


@pytest.fixture(scope="session")
def cli(rheodyn_bin):
    """Run ``rheodyn ARGS`` in the repository root; returns the completed process."""

    def run(*args, check=True):
        p = subprocess.run(
            [str(rheodyn_bin), *map(str, args)],
            cwd=ROOT,
            capture_output=True,
            text=True,
        )
        if check and p.returncode != 0:
            raise AssertionError(f"rheodyn {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
        return p

    return run


def read_csv(path):
    """A CSV table as {header: list of cells}, in column order."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {h: [r[i] for r in body] for i, h in enumerate(header)}


def floats(cells):
    """CSV cells written in Rust's shortest round-trip form, read back exactly."""
    return np.array([float(c) for c in cells])


def same(a, b):
    """Bit-for-bit equal floats (NaN equal to NaN): the same code path ran."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


def same_value(a, b):
    if isinstance(a, float) or isinstance(b, float):
        return (math.isnan(a) and math.isnan(b)) or a == b
    return a == b


def rust_e(x, digits):
    """`x` as Rust's `{:.<digits>e}` prints it: `3.4722e-3`, `1.375e0`."""
    mantissa, exp = f"{x:.{digits}e}".split("e")
    return f"{mantissa}e{int(exp)}"
