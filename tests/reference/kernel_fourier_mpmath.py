#!/usr/bin/env python3
"""Independent kernel images and single-oscillator roots for the closed-form frequency tests.

The Fourier image of the Rzhanitsyn-Koltunov kernel R(t) = A e^{-beta t} t^(alpha-1) is
    F(w) = int_0^inf R(s) e^{i w s} ds = A Gamma(alpha) (beta - i w)^(-alpha)   (principal branch)
(SPEC section 2). This script evaluates it with mpmath at 30 significant digits for every
kernel and frequency the closed-form tests use (tests/frequency_closed_form.rs,
tests/derived_quantities.rs, tests/common/catalogue.rs `Sdof::amplitude`), so those tests never
call rheodyn's own `RelaxationKernel::fourier`. The closed form itself is checked here against
direct oscillatory quadrature of the defining integral at a sample of points (to 1e-12).

It also finds, with mpmath's complex Newton iteration at 30 digits, the complex natural
frequency of each single-oscillator case of tests/frequency_modes.rs (and the paper machine's
decoupled vertical mode, tests/paper_reproduction.rs):
    m w^2 = c0 (1 - F(w)) - i w d,   Re w > 0  (the root continued from sqrt(c0/m)).

    python tests/reference/kernel_fourier_mpmath.py
        -> tests/reference/kernel_fourier_mpmath.csv, tests/reference/sdof_roots_mpmath.csv

CSV: `A,alpha,beta,f_hz,re,im` (F at w = 2 pi f_hz; f_hz is the double the tests compute, printed
with 17 significant digits) and `m,c0,d,A,alpha,beta,re,im` (the root w in rad/s, A = 0 for an
elastic spring), all with 17 significant digits.
"""
import os

import mpmath as mp

mp.mp.dps = 30
HERE = os.path.dirname(os.path.abspath(__file__))


def image(a, alpha, beta, f):
    w = 2 * mp.pi * mp.mpf(f)
    return mp.mpf(a) * mp.gamma(mp.mpf(alpha)) * mp.power(mp.mpc(beta, -w), -mp.mpf(alpha))


def image_by_quadrature(a, alpha, beta, f):
    """The defining integral: on [0, 1] with s = u^(1/alpha) (removes the weak singularity),
    on [1, inf) by oscillatory quadrature."""
    w = 2 * mp.pi * mp.mpf(f)
    a, alpha, beta = mp.mpf(a), mp.mpf(alpha), mp.mpf(beta)

    def head(u):
        s = u ** (1 / alpha)
        return mp.exp(-beta * s) * mp.expj(w * s) / alpha

    pieces = int(w / mp.pi) + 2
    near = mp.quad(head, mp.linspace(0, 1, pieces + 1))
    re = mp.quadosc(lambda s: mp.exp(-beta * s) * s ** (alpha - 1) * mp.cos(w * s), [1, mp.inf], omega=w)
    im = mp.quadosc(lambda s: mp.exp(-beta * s) * s ** (alpha - 1) * mp.sin(w * s), [1, mp.inf], omega=w)
    return a * (near + mp.mpc(re, im))


# the frequency grids exactly as the tests build them (double precision)
SDOF_GRID = [0.1 + 0.05 * i for i in range(200)]
TWO_MASS_GRID = [2.0 + 0.1 * i for i in range(300)] + [12.0]
DERIVED_GRID = [5.0, 11.5, 12.0, 12.5, 20.0]

TABLE = [
    # Sdof::reference() and the two other hereditary springs of
    # single_degree_of_freedom_matches_its_closed_form
    ((0.05, 0.3, 0.5), SDOF_GRID),
    ((0.1, 0.7, 2.0), SDOF_GRID),
    ((1.0, 1.0, 4.0), SDOF_GRID),
    # two_mass_absorber_matches_its_closed_form (main spring, absorber spring)
    ((0.01, 0.1, 0.05), TWO_MASS_GRID),
    ((0.001, 0.05, 0.025), TWO_MASS_GRID),
    # two_mass_forces_and_stroke_against_closed_form
    ((0.02, 0.2, 0.1), DERIVED_GRID),
    ((0.005, 0.1, 0.05), DERIVED_GRID),
]

# single_degree_of_freedom_root_matches_an_independent_solve: (m, c0, d, kernel or None)
ROOTS = [
    (100.0, 1e5, 0.0, (0.05, 0.3, 0.5)),
    (100.0, 1e5, 500.0, (0.1, 0.7, 2.0)),
    (100.0, 1e5, 0.0, (2.0, 1.0, 4.0)),
    # the bare paper machine's vertical mode (tests/paper_reproduction.rs): four paws of
    # c0 = 1.2951e6 N/m along x on the "mount" kernel, symmetric about G, so the x
    # translation of the 350 kg body is decoupled from the rotations
    (350.0, 4 * 1.2951e6, 0.0, (0.01, 0.1, 0.05)),
]


def main():
    # the closed form against the defining integral, a few points per kernel
    for (a, al, be), grid in TABLE:
        for f in (grid[3], grid[len(grid) // 2]):
            c, q = image(a, al, be, f), image_by_quadrature(a, al, be, f)
            err = abs(c - q) / abs(c)
            assert err < 1e-12, ((a, al, be), f, c, q, err)
    with open(os.path.join(HERE, "kernel_fourier_mpmath.csv"), "w") as out:
        out.write("A,alpha,beta,f_hz,re,im\n")
        for (a, al, be), grid in TABLE:
            for f in grid:
                z = image(a, al, be, f)
                out.write(f"{a!r},{al!r},{be!r},{f!r},{mp.nstr(z.real, 17)},{mp.nstr(z.imag, 17)}\n")
    with open(os.path.join(HERE, "sdof_roots_mpmath.csv"), "w") as out:
        out.write("m,c0,d,A,alpha,beta,re,im\n")
        for m, c0, d, k in ROOTS:
            m, c0, d = mp.mpf(m), mp.mpf(c0), mp.mpf(d)
            a, al, be = k

            def fw(w):
                img = mp.mpf(a) * mp.gamma(mp.mpf(al)) * mp.power(mp.mpc(be, 0) - 1j * w, -mp.mpf(al))
                return m * w * w - c0 * (1 - img) + 1j * w * d

            w = mp.findroot(fw, mp.mpc(mp.sqrt(c0 / m), 0))
            assert abs(fw(w)) < mp.mpf(10) ** -20 * c0 and w.real > 0, w
            out.write(f"{float(m)!r},{float(c0)!r},{float(d)!r},{a!r},{al!r},{be!r},{mp.nstr(w.real, 17)},{mp.nstr(w.imag, 17)}\n")


if __name__ == "__main__":
    main()
