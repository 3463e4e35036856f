#!/usr/bin/env python3
"""Independent frequency-domain reference for `tests/frequency_reference.rs`.

Re-derives, from SPEC §1-§2 alone (no rheodyn code), the steady response of a case file:
D(w) = sum_e c0_e [1 - F_e(w)] b_e b_e^T - i w sum_e d_e b_e b_e^T - w^2 M,  D Q = F_hat,
F(w) = A Gamma(alpha) (beta - i w)^(-alpha) (principal branch), time factor e^{-i w t},
F sin(Phi + nu) -> complex amplitude F i e^{-i nu}; and the derived channels:
observed point B(r) Q and its velocity -i w B(r) Q, support force (c0 [1 - F] - i w d) b^T Q per support and axis, the
foundation total per axis, the stroke s_k - s_{k-1} (s_0 = n^T B(p) Q_body).

Handles what the shipped machine cases use: principal or full inertia, centre of mass,
supports (stiffness, damping, material), one- or multi-stage absorbers on a coordinate axis or
a vector (tuned_hz or stiffness), harmonic forces of order 1.

    python tests/reference/frequency_channels.py cases/paper_machine.toml \
        17.77 18.79 48 49.5 50 51.25 > tests/reference/paper_machine_channels.csv

With `--input POINT:AXIS` (first argument after the case) the load is instead a unit force,
1 N along AXIS at the observed point POINT, F_hat = [B(r_in)^T n; 0] (SPEC section 1, FRF per
unit force): the observed-point rows are then the receptances (m/N) and the foundation rows
the force transmissibilities (issue 21 item 3):

    python tests/reference/frequency_channels.py tests/reference/frf_general.toml \
        --input p1:y 3 11.5 19.25 33 47.5 > tests/reference/frf_general_p1y.csv

With `--base DOF` (x, y, z, rx, ry, rz) the load is instead a unit harmonic foundation motion
u_f = e_DOF (1 m, or 1 rad about G at rest; SPEC section 1, foundation motion): every support
element's elongation is b^T Q - g^T u_f with g = B(a)^T n (the support's point a and axis n),
so F_hat = sum_e k_e b_e (g_e^T u_f), k_e = c0 [1 - F] - i w d; the observed-point rows are then
absolute displacements (the motion transmissibility), the support rows `<s>.<ax>.force` the
forces k_e (b^T Q - g^T u_f) and `<s>.<ax>.deflection` the relative elongations:

    python tests/reference/frequency_channels.py tests/reference/frf_general.toml \
        --base ry 3 11.5 19.25 33 47.5 > tests/reference/base_general_ry.csv
"""
import math
import sys
import tomllib

import numpy as np

AX = {"x": 0, "y": 1, "z": 2}
DOFS = ["x", "y", "z", "rx", "ry", "rz"]


def skew(r):
    x, y, z = r
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def bmap(r):
    return np.hstack([np.eye(3), -skew(np.asarray(r, float))])


def axis(v):
    if isinstance(v, str):
        e = np.zeros(3)
        e[AX[v]] = 1.0
        return e
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def fourier(mat, w):
    if mat is None or mat.get("kernel", "elastic") == "elastic":
        return 0.0
    a, al, be = mat["A"], mat["alpha"], mat["beta"]
    return a * math.gamma(al) * (complex(be, -w)) ** (-al)


def main():
    case = tomllib.load(open(sys.argv[1], "rb"))
    args = sys.argv[2:]
    unit_input = None
    base = None
    if args and args[0] == "--input":
        unit_input = args[1].split(":")
        args = args[2:]
    if args and args[0] == "--base":
        base = np.zeros(6)
        base[DOFS.index(args[1])] = 1.0
        args = args[2:]
    freqs = [float(f) for f in args]
    mats = case.get("materials", {})
    body = case["body"]
    absorbers = case.get("absorber", [])
    nabs = sum(len(a["mass"]) for a in absorbers)
    n = 6 + nabs
    M = np.zeros((n, n))
    inertia = np.asarray(body["inertia"], float)
    J = np.diag(inertia) if inertia.ndim == 1 else inertia
    c = skew(np.asarray(body.get("centre_of_mass", [0.0, 0.0, 0.0]), float))
    m0 = body["mass"]
    M[:3, :3] = m0 * np.eye(3)
    M[:3, 3:6] = -m0 * c
    M[3:6, :3] = m0 * c
    M[3:6, 3:6] = J + m0 * c.T @ c
    # elements: (kind, name, b, c0, d, material)
    elems = []
    for i, s in enumerate(case.get("support", [])):
        name = s.get("name", f"support{i + 1}")
        B = bmap(s["at"])
        for a in range(3):
            k = s.get("stiffness", [0, 0, 0])[a]
            d = s.get("damping", [0, 0, 0])[a]
            if k > 0 or d > 0:
                b = np.zeros(n)
                b[:6] = B[a]
                # the foundation end's motion along the element: g^T u_f, g = B(a)^T n
                g = float(B[a] @ base) if base is not None else 0.0
                elems.append(("support", f"{name}.{DOFS[a]}", a, b, k, d, mats.get(s.get("material")), g))
    idx = 6
    coord_names = [f"body.{d}" for d in DOFS]
    for ab in absorbers:
        B = bmap(ab["at"])
        nv = axis(ab["axis"])
        mat = mats.get(ab.get("material"))
        carried = B.T @ (np.eye(3) - np.outer(nv, nv)) @ B
        for k, m in enumerate(ab["mass"]):
            M[idx, idx] = m
            M[:6, :6] += m * carried
            if "tuned_hz" in ab:
                wt = 2 * math.pi * ab["tuned_hz"][k]
                c0 = m * wt * wt / (1 - fourier(mat, wt)).real
            else:
                c0 = ab["stiffness"][k]
            d = ab.get("damping", [0.0] * len(ab["mass"]))[k]
            b = np.zeros(n)
            if k == 0:
                b[:6] = nv @ B
            else:
                b[idx - 1] = 1.0
            b[idx] = -1.0
            elems.append(("stage", f"{ab['name']}.{k + 1}", None, b, c0, d, mat, 0.0))
            coord_names.append(f"{ab['name']}.{k + 1}")
            idx += 1
    load = np.zeros(n, complex)
    forces = case.get("force", [])
    if unit_input is not None:
        name, ax = unit_input
        point = next(o for o in case["observe"] if o["name"] == name)
        load[:6] = bmap(point["at"]).T @ axis(ax)
        forces = []
    if base is not None:
        forces = []
    for f in forces:
        assert f.get("kind", "harmonic") == "harmonic" and f.get("order", 1) == 1
        g = np.zeros(n)
        g[:6] = bmap(f["at"]).T @ (f["amplitude"] * axis(f["direction"]))
        nu = math.radians(f.get("phase_deg", 0.0))
        load += g * 1j * np.exp(-1j * nu)
    print("f_hz,channel,re,im")
    for fhz in freqs:
        w = 2 * math.pi * fhz
        D = -w * w * M.astype(complex)
        rhs = load.copy()
        for _, _, _, b, c0, d, mat, g in elems:
            D += (c0 * (1 - fourier(mat, w)) - 1j * w * d) * np.outer(b, b)
            rhs += (c0 * (1 - fourier(mat, w)) - 1j * w * d) * b * g
        Q = np.linalg.solve(D, rhs)
        rows = [(nm, Q[i]) for i, nm in enumerate(coord_names)]
        for o in case.get("observe", []):
            d3 = bmap(o["at"]) @ Q[:6]
            rows += [(f"{o['name']}.{DOFS[a]}", d3[a]) for a in range(3)]
            # velocity amplitude: d/dt of d e^{-iwt} is -iw d e^{-iwt}
            rows += [(f"{o['name']}.{DOFS[a]}.velocity", -1j * w * d3[a]) for a in range(3)]
        found = [0j, 0j, 0j]
        has = [False, False, False]
        for kind, nm, a, b, c0, d, mat, g in elems:
            if kind == "support":
                fe = (c0 * (1 - fourier(mat, w)) - 1j * w * d) * (b @ Q - g)
                rows.append((f"{nm}.force", fe))
                if base is not None:
                    rows.append((f"{nm}.deflection", b @ Q - g))
                found[a] += fe
                has[a] = True
        rows += [(f"foundation.{DOFS[a]}.force", found[a]) for a in range(3) if has[a]]
        for kind, nm, a, b, c0, d, mat, g in elems:
            if kind == "stage":
                rows.append((f"{nm}.stroke", -(b @ Q)))
        for nm, z in rows:
            print(f"{fhz!r},{nm},{z.real:.17e},{z.imag:.17e}")


main()
