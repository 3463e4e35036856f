#!/usr/bin/env python3
"""Check that an HDF5 file follows the SPEC section 6 `simulate` layout, using h5py.

Usage: h5py_check.py FILE.h5 [--require-complete]

Checks:
  * root attributes software, version, format_version, created_utc, command_line, dt_s,
    every, history, tolerance, steps_written, complete are present (created_utc looks like
    ISO 8601 UTC, complete is a boolean, steps_written an integer);
  * /input/case.toml is a scalar string dataset;
  * /time, /rotor/speed_hz, /rotor/phase_rad and /body/{displacement,velocity,acceleration}/
    {x,y,z,rx,ry,rz} exist, and these and every other dataset under /absorbers and /observe
    are 1-D float64 of one common length (= steps_written), with ASCII string `units` and
    `long_name` attributes, chunked, with the shuffle filter and gzip compression;
  * with --require-complete, `complete` is true and there is no `stop_reason`.

Exit status 0 when every check passes, 1 with one line per problem otherwise, 2 when the
file cannot be opened.
"""

import re
import sys

import h5py
import numpy as np

ROOT_ATTRS = [
    "software", "version", "format_version", "created_utc", "command_line",
    "dt_s", "every", "history", "tolerance", "steps_written", "complete",
]
AXES = ["x", "y", "z", "rx", "ry", "rz"]
REQUIRED = ["time", "rotor/speed_hz", "rotor/phase_rad"] + [
    f"body/{q}/{a}" for q in ("displacement", "velocity", "acceleration") for a in AXES
]


def is_ascii_str_attr(obj, name):
    if name not in obj.attrs:
        return f"missing attribute {name!r}"
    v = obj.attrs[name]
    if isinstance(v, bytes):
        try:
            v = v.decode("ascii")
        except UnicodeDecodeError:
            return f"attribute {name!r} is not ASCII"
    if not isinstance(v, str):
        return f"attribute {name!r} is not a string (got {type(v).__name__})"
    if not v.isascii():
        return f"attribute {name!r} is not ASCII: {v!r}"
    return None


def check(path, require_complete):
    problems = []
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        print(f"{path}: cannot open: {e}", file=sys.stderr)
        sys.exit(2)
    complete = False
    lengths = {}
    channels = []
    with f:
        for a in ROOT_ATTRS:
            if a not in f.attrs:
                problems.append(f"root attribute {a!r} missing")
        if "created_utc" in f.attrs:
            s = f.attrs["created_utc"]
            s = s.decode() if isinstance(s, bytes) else str(s)
            if not re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d(\.\d+)?Z", s):
                problems.append(f"created_utc {s!r} is not ISO 8601 UTC")
        if "complete" in f.attrs:
            c = f.attrs["complete"]
            if not isinstance(c, (bool, np.bool_)):
                problems.append(f"complete is not a boolean (got {type(c).__name__})")
            elif require_complete and not c:
                problems.append("complete is false")
        if require_complete and "stop_reason" in f.attrs:
            problems.append(f"stop_reason present: {f.attrs['stop_reason']!r}")
        steps = None
        complete = bool(f.attrs.get("complete", False))
        if "steps_written" in f.attrs:
            s = f.attrs["steps_written"]
            if not isinstance(s, (int, np.integer)):
                problems.append(f"steps_written is not an integer (got {type(s).__name__})")
            else:
                steps = int(s)
        if "dt_s" in f.attrs and not isinstance(f.attrs["dt_s"], (float, np.floating)):
            problems.append("dt_s is not a float")

        case = f.get("input/case.toml")
        if not isinstance(case, h5py.Dataset):
            problems.append("/input/case.toml missing or not a dataset")
        elif case.shape != () or h5py.check_string_dtype(case.dtype) is None:
            problems.append(f"/input/case.toml is not a scalar string (shape {case.shape}, dtype {case.dtype})")

        channels = list(REQUIRED)
        for top in ("absorbers", "observe"):
            if top in f:
                f[top].visititems(
                    lambda name, obj, top=top: channels.append(f"{top}/{name}")
                    if isinstance(obj, h5py.Dataset) else None
                )
        lengths = {}
        for name in channels:
            ds = f.get(name)
            if not isinstance(ds, h5py.Dataset):
                problems.append(f"/{name} missing or not a dataset")
                continue
            if ds.ndim != 1:
                problems.append(f"/{name} is {ds.ndim}-D, not 1-D")
            if ds.dtype != np.dtype("<f8"):
                problems.append(f"/{name} has dtype {ds.dtype}, not float64")
            for a in ("units", "long_name"):
                p = is_ascii_str_attr(ds, a)
                if p:
                    problems.append(f"/{name}: {p}")
            if ds.chunks is None:
                problems.append(f"/{name} is not chunked")
            if not ds.shuffle:
                problems.append(f"/{name} has no shuffle filter")
            if ds.compression != "gzip":
                problems.append(f"/{name} is not gzip-compressed (compression={ds.compression})")
            if ds.maxshape != (None,):
                problems.append(f"/{name} is not extensible (maxshape {ds.maxshape})")
            lengths[name] = ds.shape[0] if ds.ndim == 1 else None
        distinct = set(lengths.values())
        if len(distinct) > 1:
            problems.append("datasets differ in length: " + ", ".join(f"/{k}={v}" for k, v in lengths.items()))
        elif distinct and steps is not None and distinct != {steps}:
            problems.append(f"datasets hold {distinct.pop()} rows but steps_written = {steps}")
        if "time" in f and not problems:
            t = f["time"][()]
            if t.size > 1 and not np.all(np.diff(t[np.isfinite(t)]) >= 0):
                problems.append("/time is not non-decreasing")

    if problems:
        for p in problems:
            print(f"{path}: {p}", file=sys.stderr)
        sys.exit(1)
    print(f"{path}: OK: {len(channels)} channels x {next(iter(lengths.values()), 0)} rows, "
          f"complete={complete}")


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    flags = {a for a in argv[1:] if a.startswith("--")}
    if len(args) != 1 or flags - {"--require-complete"}:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    check(args[0], "--require-complete" in flags)


if __name__ == "__main__":
    main(sys.argv)
