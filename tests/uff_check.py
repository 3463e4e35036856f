"""A real reader of rheodyn's UFF exports: pyuff reads every dataset of the three files
(response spectra and order tracks, UFF58; mode shapes, UFF55) and each value is compared
with the same numbers in the full-precision CSV outputs of the same case and flags.

    python tests/uff_check.py RESPONSE.uff RESPONSE.csv MODES.uff MODES.modes.csv ORDERS.uff ORDERS.csv [FRF.uff FRF.csv]

FRF.uff / FRF.csv: `response --input POINT:AXIS` as UFF58 FRFs (function type 4, the
accelerance of every observed point and axis, reference = the input) and as its CSV table.

Tolerances are the digits the UFF fields hold (src/output/uff.rs): values in 20-column
fields (the ordinates of 58) to 1e-12 relative; values in 13-column fields (the abscissa
of 58; the shapes and eigenvalues of 55) to 1e-9 of the largest magnitude of their set.
A binary dataset 58b (`--uff-binary`) holds every value as an IEEE double: its abscissa
must equal the CSV's (full-precision) values to 1e-15 relative, each value, and its
ordinates to 1e-12 relative (the CSV holds them as magnitude and phase).
Exit 1 on the first mismatch, with what and where.
"""

import csv
import math
import sys

import numpy as np
import pyuff

WIDE = 1e-12
NARROW = 1e-9
EXACT = 1e-15


def abscissa(what, s, want):
    """The abscissa of dataset 58 `s` against `want`: exact in 58b, else 13-column digits."""
    if s.get("binary"):
        close(what, s["x"], want, EXACT)
    else:
        close(what, s["x"], want, NARROW, scale=np.max(np.abs(want)))


def fail(msg):
    print(f"uff_check: {msg}", file=sys.stderr)
    sys.exit(1)


def table(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    out = {}
    for i, h in enumerate(header):
        try:
            out[h] = np.array([float(r[i]) for r in body])
        except ValueError:
            pass  # a text column (the modes' dominant coordinate)
    return out, header


def close(what, got, want, rel, scale=None):
    got = np.asarray(got)
    want = np.asarray(want)
    if got.shape != want.shape:
        fail(f"{what}: {got.shape} values read, {want.shape} expected")
    if scale is None:
        tol = rel * np.abs(want)
    else:
        tol = np.full(want.shape, rel * scale)
    err = np.abs(got - want)
    bad = np.nonzero(err > tol)[0]
    if bad.size:
        i = bad[0]
        fail(f"{what}: value {i}: read {got[i]!r}, written {want[i]!r} (|error| {err[i]:.3e} > {tol[i]:.3e})")


def datasets(path, kind):
    sets = pyuff.UFF(path).read_sets()
    if isinstance(sets, dict):
        sets = [sets]
    if not sets:
        fail(f"{path}: no dataset")
    for s in sets:
        if s["type"] != kind:
            fail(f"{path}: dataset {s['type']}, expected {kind}")
    return sets


def points_of(header, suffix):
    """Observed point names in case order: columns `<point>.x<suffix>` that are not body."""
    return [h[: -len(".x" + suffix)] for h in header if h.endswith(".x" + suffix) and not h.startswith("body.")]


AXES = ["x", "y", "z", "rx", "ry", "rz"]


def check_response(uff_path, csv_path):
    cols, header = table(csv_path)
    f = cols["f_hz"]
    w2 = (2 * math.pi * f) ** 2
    points = points_of(header, ".amp_m")
    sets = datasets(uff_path, 58)
    expected = []
    for p, name in enumerate(points):
        for d, ax in enumerate(AXES[:3]):
            amp, ph = cols[f"{name}.{ax}.amp_m"], cols[f"{name}.{ax}.phase_deg"]
            expected.append((p + 1, d + 1, name, -w2 * amp * np.exp(1j * np.radians(ph))))
    for d, ax in enumerate(AXES):
        unit = "amp_rad" if ax.startswith("r") else "amp_m"
        key = f"body.{ax}.{unit}"
        if key in cols:
            amp, ph = cols[key], cols[f"body.{ax}.phase_deg"]
            expected.append((1000, d + 1, "G", -w2 * amp * np.exp(1j * np.radians(ph))))
    if len(sets) != len(expected):
        fail(f"{uff_path}: {len(sets)} functions, expected {len(expected)}")
    for s, (node, direction, name, a) in zip(sets, expected):
        what = f"{uff_path}: node {node} dir {direction}"
        if (s["rsp_node"], s["rsp_dir"]) != (node, direction) or not s["id1"].startswith(name + " "):
            fail(f"{what}: dataset is node {s['rsp_node']} dir {s['rsp_dir']} ({s['id1']!r})")
        if (s["func_type"], s["ord_data_type"], s["abscissa_spec_data_type"], s["ordinate_spec_data_type"]) != (12, 6, 18, 12):
            fail(f"{what}: function type / data type / axes {s['func_type']} {s['ord_data_type']} {s['abscissa_spec_data_type']} {s['ordinate_spec_data_type']}")
        abscissa(f"{what} frequency", s, f)
        close(f"{what} acceleration", s["data"], a, WIDE)
    return len(sets)


def check_modes(uff_path, modes_csv):
    shapes_csv = modes_csv[: -len(".modes.csv")] + ".shapes.csv"
    modes, _ = table(modes_csv)
    shapes, header = table(shapes_csv)
    points = points_of(header, ".re")
    sets = datasets(uff_path, 55)
    if len(sets) != len(modes["mode"]):
        fail(f"{uff_path}: {len(sets)} mode shapes, expected {len(modes['mode'])}")
    for m, s in enumerate(sets):
        what = f"{uff_path}: mode {m + 1}"
        if (s["analysis_type"], s["data_ch"], s["data_type"], s["mode_n"]) != (3, 2, 5, m + 1):
            fail(f"{what}: analysis / characteristic / data type / mode {s['analysis_type']} {s['data_ch']} {s['data_type']} {s['mode_n']}")
        eig = -modes["decay_1_per_s"][m] + 2j * math.pi * modes["f_hz"][m]
        close(f"{what} eigenvalue", [s["eig"]], [eig], NARROW, scale=abs(eig))

        def comp(key):
            if f"{key}.re" not in shapes:
                return 0j
            return complex(shapes[f"{key}.re"][m], -shapes[f"{key}.im"][m])

        nodes = [(p + 1, [comp(f"{n}.{a}") for a in AXES[:3]]) for p, n in enumerate(points)]
        nodes.append((1000, [comp(a) for a in AXES[:3]]))
        if list(s["node_nums"]) != [n for n, _ in nodes]:
            fail(f"{what}: nodes {list(s['node_nums'])}, expected {[n for n, _ in nodes]}")
        for a, key in enumerate(["r1", "r2", "r3"]):
            want = [v[a] for _, v in nodes]
            close(f"{what} {AXES[a]}", s[key], want, NARROW, scale=1.0)
    return len(sets)


def check_orders(uff_path, csv_path):
    cols, header = table(csv_path)
    sets = datasets(uff_path, 58)
    channels = [h[: -len(".amplitude")] for h in header if h.endswith(".amplitude")]
    by_name = {}
    for s in sets:
        name, _, order = s["id1"].rpartition(" order ")
        by_name[(name, int(order))] = s
    checked = 0
    for k in sorted(set(int(v) for v in cols["order"])):
        rows = cols["order"] == k
        rpm = cols["rpm"][rows]
        close(f"{csv_path}: order {k} rpm", rpm, 60 * cols["speed_hz"][rows], 1e-15)
        for c in channels:
            point = c.split(".")[0]
            s = by_name.get((c, k))
            if s is None:
                if point == "body" or (c.split(".")[1] in ("accel", "displacement", "velocity") and not c.startswith("body.")):
                    fail(f"{uff_path}: no order {k} track of {c}")
                continue
            what = f"{uff_path}: {c} order {k}"
            if (s["func_type"], s["ord_data_type"], s["abscissa_spec_data_type"], s["z_axis_spec_data_type"], s["z_axis_value"]) != (0, 6, 19, 20, k):
                fail(f"{what}: function / data type / axes / order {s['func_type']} {s['ord_data_type']} {s['abscissa_spec_data_type']} {s['z_axis_spec_data_type']} {s['z_axis_value']}")
            want = cols[f"{c}.amplitude"][rows] * np.exp(1j * np.radians(cols[f"{c}.phase_deg"][rows]))
            abscissa(f"{what} rpm", s, rpm)
            close(f"{what} amplitude", s["data"], want, WIDE)
            checked += 1
    if checked != len(sets):
        fail(f"{uff_path}: {len(sets)} tracks, {checked} matched the CSV")
    return checked


def check_frf(uff_path, csv_path):
    cols, header = table(csv_path)
    f = cols["f_hz"]
    points = points_of(header, ".accelerance_m_s2_n")
    sets = datasets(uff_path, 58)
    expected = []
    for p, name in enumerate(points):
        for d, ax in enumerate(AXES[:3]):
            amp = cols[f"{name}.{ax}.accelerance_m_s2_n"]
            ph = cols[f"{name}.{ax}.accelerance_phase_deg"]
            # the file is in e^{+iwt}: the conjugate of rheodyn's amplitude
            expected.append((p + 1, d + 1, name, amp * np.exp(-1j * np.radians(ph))))
    if len(sets) != len(expected):
        fail(f"{uff_path}: {len(sets)} functions, expected {len(expected)}")
    refs = {(s["ref_node"], s["ref_dir"]) for s in sets}
    if len(refs) != 1:
        fail(f"{uff_path}: the FRFs do not share one reference: {refs}")
    for s, (node, direction, name, a) in zip(sets, expected):
        what = f"{uff_path}: node {node} dir {direction}"
        if (s["rsp_node"], s["rsp_dir"]) != (node, direction):
            fail(f"{what}: dataset is node {s['rsp_node']} dir {s['rsp_dir']}")
        if (s["func_type"], s["ord_data_type"], s["ordinate_spec_data_type"], s["orddenom_spec_data_type"]) != (4, 6, 12, 13):
            fail(f"{what}: function type / data type / axes {s['func_type']} {s['ord_data_type']} {s['ordinate_spec_data_type']} {s['orddenom_spec_data_type']}")
        abscissa(f"{what} frequency", s, f)
        close(f"{what} accelerance", s["data"], a, WIDE)
    return len(sets)


def main():
    if len(sys.argv) not in (7, 9):
        fail(__doc__)
    n = check_response(sys.argv[1], sys.argv[2])
    m = check_modes(sys.argv[3], sys.argv[4])
    o = check_orders(sys.argv[5], sys.argv[6])
    r = check_frf(sys.argv[7], sys.argv[8]) if len(sys.argv) == 9 else 0
    forms = sorted({"58b (binary)" if s.get("binary") else "58 (ASCII)"
                    for p in sys.argv[1:2] + sys.argv[5:6] + sys.argv[7:8] for s in datasets(p, 58)})
    print(f"uff_check: function data as {', '.join(forms)}: {n} response spectra, {m} mode shapes, {o} order tracks, {r} FRFs read by pyuff "
          f"{pyuff.__version__ if hasattr(pyuff, '__version__') else ''} equal to the CSV values")


if __name__ == "__main__":
    main()
