#!/usr/bin/env python3
"""Reference values of a three-term kernel R(s) = sum_i A_i exp(-beta_i s) s^(alpha_i - 1).

Terms (A, alpha, beta): (0.004, 0.1, 0.05), (0.5, 0.5, 40), (30, 1, 400); int R = 0.266.

1. Fourier image F(w) = int_0^inf R(s) e^{i w s} ds, computed two independent ways at 40
   digits and cross-checked to 1e-25 relative:
   a. the closed form sum_i A_i Gamma(alpha_i) (beta_i - i w)^(-alpha_i) (principal branch);
   b. mpmath.quad along the ray s = t e^{i pi/4} (Cauchy: the integrand is analytic in the
      sector and decays there), with t = v^(1/alpha_i) removing the endpoint singularity.
   Rows "F,w,re,im".
2. Product-trapezoidal interval weights a_j, b_j (see weights_mpmath.py) of the whole kernel,
   the sum of the terms' weights (the weights are linear in R), each from lower incomplete
   gamma functions at 80 digits: M_p = beta^-(alpha+p) gamma(alpha+p, beta s0, beta s1),
   a_j = ((j+1)h M0 - M1)/h, b_j = (M1 - jh M0)/h; cross-checked against mpmath.quad of the
   summed kernel against the hat functions (50 digits) to 1e-25. Rows "W,h,j,a,b".
Usage: python multi_term_mpmath.py > multi_term_mpmath.csv
"""
import sys
import mpmath as mp

TERMS = [("0.004", "0.1", "0.05"), ("0.5", "0.5", "40"), ("30", "1", "400")]
OMEGAS = ["0", "1e-3", "0.3", "6.283185307179586", "62.83185307179586", "314.1592653589793",
          "1000", "6283.185307179586", "1e5"]
HS = ["1e-3", "1e-4"]
JS = [0, 1, 2, 10, 1000, 100000]


def terms():
    return [(mp.mpf(a), mp.mpf(al), mp.mpf(b)) for a, al, b in TERMS]


def fourier_closed(w):
    return sum(a * mp.gamma(al) * (b - 1j * w) ** (-al) for a, al, b in terms())


def fourier_ray(w):
    e = mp.exp(1j * mp.pi / 4)
    total = mp.mpc(0)
    for a, al, b in terms():
        z = (b - 1j * w) * e
        # int_0^inf a (t e)^(al-1) exp(-z t) e dt, t = v^(1/al): t^(al-1) dt = dv/al
        f = lambda v: a * e ** al * mp.exp(-z * v ** (1 / al)) / al
        total += mp.quad(f, [0, 1, 10, mp.inf])
    return total


def weights_gamma(h, j):
    mp.mp.dps = 80
    s0, s1 = j * h, (j + 1) * h
    wa, wb = mp.mpf(0), mp.mpf(0)
    for a, al, b in terms():
        m0 = b ** (-al) * mp.gammainc(al, b * s0, b * s1)
        m1 = b ** (-al - 1) * mp.gammainc(al + 1, b * s0, b * s1)
        wa += a * (s1 * m0 - m1) / h
        wb += a * (m1 - s0 * m0) / h
    return wa, wb


def weights_quad(h, j):
    mp.mp.dps = 50
    wa, wb = mp.mpf(0), mp.mpf(0)
    for a, al, b in terms():
        x = b * h
        if j == 0:
            p = 1 / al
            scale = a * h ** al
            wa += scale * mp.quad(lambda v: mp.exp(-x * v ** p) * (1 - v ** p) / al, [0, 1])
            wb += scale * mp.quad(lambda v: mp.exp(-x * v ** p) * v ** p / al, [0, 1])
        else:
            jm = mp.mpf(j)
            scale = a * h ** al * mp.exp(-x * j) * jm ** (al - 1)
            f = lambda u: mp.exp(-x * u) * ((jm + u) / jm) ** (al - 1)
            wa += scale * mp.quad(lambda u: f(u) * (1 - u), [0, 1])
            wb += scale * mp.quad(lambda u: f(u) * u, [0, 1])
    return wa, wb


def main():
    out = sys.stdout
    out.write("kind,x,j,re_or_a,im_or_b\n")
    for ws in OMEGAS:
        mp.mp.dps = 40
        w = mp.mpf(ws)
        c = fourier_closed(w)
        r = fourier_ray(w)
        if abs(c - r) > mp.mpf("1e-25") * abs(c):
            raise SystemExit(f"F({ws}): closed form {c} and ray quadrature {r} disagree")
        out.write(f"F,{ws},0,{mp.nstr(c.real, 25)},{mp.nstr(c.imag, 25)}\n")
    for hs in HS:
        for j in JS:
            h = mp.mpf(hs)
            ga, gb = weights_gamma(h, j)
            qa, qb = weights_quad(h, j)
            mp.mp.dps = 80
            if abs(ga - qa) > mp.mpf("1e-25") * abs(ga) or abs(gb - qb) > mp.mpf("1e-25") * abs(gb):
                raise SystemExit(f"h={hs} j={j}: gamma {ga}, {gb} vs quad {qa}, {qb}")
            out.write(f"W,{hs},{j},{mp.nstr(ga, 25)},{mp.nstr(gb, 25)}\n")


if __name__ == "__main__":
    main()
