#!/usr/bin/env python3
"""Reference product-trapezoidal weights of R(s) = A exp(-beta s) s^(alpha-1).

a_j = int_{jh}^{(j+1)h} R(s) ((j+1)h - s)/h ds,   b_j = int R(s) (s - jh)/h ds.

Computed two independent ways and cross-checked:
  1. mpmath.quad at 50 digits (tanh-sinh) in the local variable s = h (j + u), u in [0, 1],
     with the factor A h^alpha e^{-beta h j} j^(alpha-1) taken outside (quad's stopping rule is
     absolute: unnormalised tiny integrands came out up to 3e-12 off, which check 2 caught);
     for j = 0 after the substitution s = h v^(1/alpha), which removes the endpoint
     singularity (s^(alpha-1) ds = h^alpha/alpha dv);
  2. closed form via lower incomplete gamma functions at 80 digits,
     int_{s0}^{s1} e^{-beta s} s^(c-1) ds = beta^-c [gamma(c, beta s1) - gamma(c, beta s0)],
     a_j = ((j+1)h M0 - M1)/h, b_j = (M1 - jh M0)/h  (the cancellation is harmless at 80 digits).
The quad value is written when both agree to 1e-30 relative. Usage:
  python weights_mpmath.py > weights_mpmath.csv
"""
import sys
import mpmath as mp

ALPHAS = ["0.01", "0.05", "0.1", "0.5", "0.9", "0.999", "1"]
# values of beta*h (h = 0.001, A = 0.01)
XS = ["1e-12", "1e-6", "1e-3", "0.05", "0.5", "5"]
JS = [0, 1, 2, 10, 1000, 1000000]
A = "0.01"
H = "0.001"


def by_quad(alpha, beta, a, h, j):
    # mpmath.quad stops on an absolute error estimate, so the integrands are normalised to
    # O(1) first: the factor A h^alpha e^{-beta h j} is taken outside.
    mp.mp.dps = 50
    x = beta * h
    scale = a * h**alpha * mp.exp(-x * j)
    if j == 0:
        p = 1 / alpha
        fa = lambda v: mp.exp(-x * v**p) * (1 - v**p) / alpha
        fb = lambda v: mp.exp(-x * v**p) * v**p / alpha
        return scale * mp.quad(fa, [0, 1]), scale * mp.quad(fb, [0, 1])
    # s = h (j + u): the linear factors become 1 - u and u exactly (no cancellation near the
    # interval ends, where tanh-sinh clusters its nodes); (j+u)^(alpha-1) is scaled by j^(1-alpha)
    jm = mp.mpf(j)
    f = lambda u: mp.exp(-x * u) * ((jm + u) / jm) ** (alpha - 1)
    s = scale * jm ** (alpha - 1)
    return s * mp.quad(lambda u: f(u) * (1 - u), [0, 1]), s * mp.quad(lambda u: f(u) * u, [0, 1])


def by_gamma(alpha, beta, a, h, j):
    mp.mp.dps = 80
    s0, s1 = j * h, (j + 1) * h
    m0 = beta ** (-alpha) * mp.gammainc(alpha, beta * s0, beta * s1)
    m1 = beta ** (-alpha - 1) * mp.gammainc(alpha + 1, beta * s0, beta * s1)
    return a * (s1 * m0 - m1) / h, a * (m1 - s0 * m0) / h


def main():
    out = sys.stdout
    out.write("alpha,beta,A,h,j,a,b\n")
    for al in ALPHAS:
        for xs in XS:
            for j in JS:
                mp.mp.dps = 80
                alpha, a, h = mp.mpf(al), mp.mpf(A), mp.mpf(H)
                beta = mp.mpf(xs) / h
                # skip rows whose weights underflow double precision
                if beta * h * j > 600:
                    continue
                qa, qb = by_quad(alpha, beta, a, h, j)
                ga, gb = by_gamma(alpha, beta, a, h, j)
                mp.mp.dps = 80
                for q, g in ((qa, ga), (qb, gb)):
                    if abs(q - g) > mp.mpf("1e-30") * abs(g):
                        raise SystemExit(f"disagree alpha={al} x={xs} j={j}: {q} vs {g}")
                mp.mp.dps = 40
                out.write(
                    f"{al},{mp.nstr(beta, 20)},{A},{H},{j},{mp.nstr(qa, 25)},{mp.nstr(qb, 25)}\n"
                )


if __name__ == "__main__":
    main()
