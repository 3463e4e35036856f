#!/usr/bin/env python3
r"""
sdof_laplace.py -- high-precision reference solutions for the time-domain
tests of rheodyn (single-degree-of-freedom body on a hereditary mount).

Equation of motion (body at rest at t = 0, x(0) = x'(0) = 0):

    m x''(t) + d x'(t) + c0 [ x(t) - \int_0^t R(t-tau) x(tau) dtau ] = f(t),
    R(t) = A exp(-beta t) t^(alpha-1)                        (Rabotnov-type
                                                              / fractional-
                                                              exponential)
Laplace transform (principal branch of (s+beta)^(-alpha), cut s <= -beta):

    X(s) = F(s) / D(s),
    D(s) = m s^2 + d s + c0 (1 - A Gamma(alpha) (s+beta)^(-alpha)).

    int_0^inf R dt = A Gamma(alpha) beta^(-alpha)  (must be < 1: positive
                                                    static stiffness)
Loads:  sine  f = F0 sin(w t)  ->  F(s) = F0 w / (s^2 + w^2)
        step  f = F0 (t > 0)   ->  F(s) = F0 / s

Methods
-------
Method A (exact decomposition, used for the CSV output):
    x(t) = sum of residues of X(s) e^{st}
             * load poles  (+-iw -> Im[F0 e^{iwt}/D(iw)];  0 -> F0/D(0))
             * system poles s_k (zeros of D on the principal sheet):
               F(s_k) e^{s_k t} / D'(s_k)
           + branch-cut integral
             x_cut(t) = -(1/pi) int_0^inf F(s) Im[1/D(-beta-r+i0)] e^{st} dr,
             s = -beta - r, (s+beta)^(-alpha) = r^(-alpha) e^{-i pi alpha}
             on the upper lip.  Quadrature in u = ln r, one Gauss-Legendre
             panel per decade of r from 1e-40 to 1e10 (nodes/weights and
             F(s) Im[1/D] computed once, reused for all t); 30 vs 20 nodes per
             decade gives the error estimate, and adaptive tanh-sinh
             (mpmath.quad with break points down to the scale of the real
             pole's distance from the branch point) is compared at 3 times.
    System poles: alpha = p/q is rational, so with s + beta = v^q the
    function v^p D(v^q - beta) is a polynomial of degree 2q+p; all its roots
    are found with mpmath.polyroots, the principal sheet is |arg v| < pi/q.
    The roots are polished with mpmath.findroot on D(s) itself, and the
    count is verified independently with the argument principle
    (1/2 pi i) \oint D'/D ds on a keyhole contour around the cut
    (|s+beta| = R_big, both cut lips, |s+beta| = 1e-40) evaluated with
    mpmath.quad; a bound check shows there are no zeros with |s+beta| > R_big.
    Consistency checks: x(0) = 0 (residues and cut integral cancel) and the
    imaginary part of the residue sum vanishes.

Method B (numerical inverse Laplace, independent of the pole/cut analysis):
    mpmath.invertlaplace(X, t, method='dehoog') at every 5th output time; the
    degree grows with the dimensionless time tau = t * Omega
    (Omega = max(w, max|Im s_k|)), degree = 40 + 0.6 tau (dehoog then works
    with 1.38*degree digits internally).  A convergence check at t_end
    with degree + 30 is reported.
Method C: mpmath.invertlaplace(..., method='talbot', degree 200) at a subset of
    small times (tau <= 60) only (Talbot is unreliable for oscillatory
    solutions at larger t).

Case sdof_exp_sine (alpha = 1, exponential kernel, no branch cut):
    Method A: residues of the rational X(s) (cubic system polynomial
              (m s^2+d s+c0)(s+beta) - c0 A, roots by polyroots).
    Method D: equivalent 3rd-order ODE with internal variable
              z = int_0^t e^{-beta(t-tau)} x dtau  (z' = x - beta z):
              y = (x, x', z),  y' = M y + b f(t),
              y(t) = y_p(t) - expm(M t) y_p(0),
              y_p(t) = Im[(i w I - M)^{-1} b F0 e^{i w t}]   (variation of
              constants solved in closed form; mpmath.expm).
    Method B (de Hoog) as well.

Steady-state check (sine loads): the load-pole residue part is
    x_ss(t) = Im[F0 e^{iwt} / D(iw)], amplitude |F0/D(iw)|; it is compared
    with |F0 / (c0 (1 - F(w)) - m w^2 - i w d)|, F(w) = A Gamma(alpha)
    (beta - i w)^(-alpha) (time factor e^{-iwt} convention); the remaining
    transient x - x_ss at t_end is reported.

Outputs (in the directory of this script):
    sdof_rk_sine.csv, sdof_rk_step.csv, sdof_paper_sine.csv,
    sdof_damped_sine.csv, sdof_exp_sine.csv, sdof_a005_sine.csv  (header "t,x", 17 significant
    digits, x from method A), sdof_summary.txt.

How to run:
    nice /work/venv/bin/python tests/reference/sdof_laplace.py [--jobs 2]
        [--case NAME ...] [--summary FILE]
    (--case restricts the run; the summary then only contains those cases, and --summary
    names its file: sdof_a005_sine was added later, by
    `--case sdof_a005_sine --summary sdof_a005_summary.txt`.)
Runtime: about 7 min wall with --jobs 2 on a shared 2-core machine
    (method B dominates; ~12 min CPU in total).  Working precision 30 digits (method A).
"""
import argparse
import math
import os
import sys
import time
from fractions import Fraction

import mpmath as mp

HERE = os.path.dirname(os.path.abspath(__file__))
DPS = 30
BSTRIDE = 5     # method B is evaluated at every BSTRIDE-th output time

CASES = [
    dict(name='sdof_rk_sine', m=100, d=0, c0='1e5', A='0.05', alpha='0.3',
         beta='0.5', load='sine', F0=100, fhz=3, t_end=4, dt='0.01'),
    dict(name='sdof_rk_step', m=100, d=0, c0='1e5', A='0.05', alpha='0.3',
         beta='0.5', load='step', F0=100, fhz=None, t_end=4, dt='0.01'),
    dict(name='sdof_paper_sine', m=350, d=0, c0='5.1804e6', A='0.01',
         alpha='0.1', beta='0.05', load='sine', F0=15, fhz=50, t_end='0.5',
         dt='0.001'),
    dict(name='sdof_damped_sine', m=100, d=200, c0='1e5', A='0.1',
         alpha='0.7', beta='2.0', load='sine', F0=100, fhz=4, t_end=4,
         dt='0.01'),
    dict(name='sdof_a005_sine', m=100, d=0, c0='1e5', A='0.02', alpha='0.05',
         beta='0.5', load='sine', F0=100, fhz=3, t_end=4, dt='0.01'),
    dict(name='sdof_exp_sine', m=100, d=0, c0='1e5', A='2.0', alpha='1',
         beta='4.0', load='sine', F0=100, fhz=3, t_end=4, dt='0.01'),
]


def fmt(v):
    """17 significant digits, scientific notation (plain 0.0 for zero)."""
    return mp.nstr(mp.mpf(v), 17, strip_zeros=False, min_fixed=1, max_fixed=0)


class Model:
    def __init__(self, c):
        self.c = c
        self.name = c['name']
        self.m = mp.mpf(c['m'])
        self.d = mp.mpf(c['d'])
        self.c0 = mp.mpf(c['c0'])
        self.A = mp.mpf(c['A'])
        self.alpha = mp.mpf(c['alpha'])
        self.beta = mp.mpf(c['beta'])
        self.F0 = mp.mpf(c['F0'])
        self.load = c['load']
        self.w = 2 * mp.pi * c['fhz'] if c['fhz'] else None
        self.AG = self.A * mp.gamma(self.alpha)
        self.intR = self.AG * self.beta ** (-self.alpha)
        self.frac = Fraction(c['alpha'])
        self.t_end = mp.mpf(c['t_end'])
        self.dt = mp.mpf(c['dt'])
        self.nt = int(mp.nint(self.t_end / self.dt)) + 1
        self.times = [k * self.dt for k in range(self.nt)]
        self.exp_kernel = (self.frac == 1)

    # ---- transforms -------------------------------------------------
    def F(self, s):
        if self.load == 'sine':
            return self.F0 * self.w / (s * s + self.w ** 2)
        return self.F0 / s

    def D(self, s):
        return (self.m * s * s + self.d * s
                + self.c0 * (1 - self.AG * (s + self.beta) ** (-self.alpha)))

    def Dp(self, s):
        return (2 * self.m * s + self.d + self.c0 * self.AG * self.alpha
                * (s + self.beta) ** (-self.alpha - 1))

    def X(self, s):
        return self.F(s) / self.D(s)

    def D_polar(self, rho, phi):
        """D and D' at s = -beta + rho e^{i phi}, phi in [-pi, pi], with the
        principal branch written explicitly (phi = +-pi: the two cut lips)."""
        P = rho ** (-self.alpha) * mp.expj(-self.alpha * phi)
        s = -self.beta + rho * mp.expj(phi)
        Dv = self.m * s * s + self.d * s + self.c0 * (1 - self.AG * P)
        Dpv = (2 * self.m * s + self.d
               + self.c0 * self.AG * self.alpha * P / (rho * mp.expj(phi)))
        return s, Dv, Dpv

    # ---- system poles -------------------------------------------------
    def find_poles(self):
        p, q = self.frac.numerator, self.frac.denominator
        m, d, c0, b = self.m, self.d, self.c0, self.beta
        deg = 2 * q + p
        co = [mp.mpf(0)] * (deg + 1)          # co[k]: coefficient of v^k
        co[2 * q + p] += m
        co[q + p] += -2 * m * b + d
        co[p] += m * b * b - d * b + c0
        co[0] += -c0 * self.AG
        with mp.workdps(80):
            vr = mp.polyroots(co[::-1], maxsteps=2000, extraprec=400)
        poles, margins = [], []
        for v in vr:
            a = abs(mp.arg(v))
            margins.append(a - mp.pi / q)
            if a < mp.pi / q:
                s0 = v ** q - b
                with mp.workdps(2 * DPS):
                    s = mp.findroot(self.D, mp.mpc(s0), solver='newton', df=self.Dp,
                                    verify=False)
                    self.polish_shift = max(getattr(self, 'polish_shift', 0),
                                            abs(s - s0) / abs(s0 + b))
                    assert abs(self.D(s)) < self.c0 * mp.mpf(10) ** (-DPS)
                s = +s
                if abs(mp.im(s)) < mp.mpf(10) ** (-DPS + 5):
                    s = mp.mpc(mp.re(s), 0)
                poles.append(s)
        poles.sort(key=lambda z: (float(mp.im(z)), float(mp.re(z))))
        # smallest distance of an off-sheet root to the sheet boundary
        off = [x for x in margins if x > 0]
        self.poles = poles
        self.polydeg = deg
        self.min_offsheet_margin = min(off) if off else None
        return poles

    def winding_count(self):
        """Argument principle on keyhole contour around the cut."""
        # radius beyond which D cannot vanish:  m(R-b)^2 > d(R+b) + c0(1+AG R^-a)
        Om = max([abs(z) for z in self.poles] + [1])
        R = 10 * Om + 10 * self.beta
        m, d, c0, b, AG, a = self.m, self.d, self.c0, self.beta, self.AG, self.alpha
        bound_ok = m * (R - b) ** 2 > d * (R + b) + c0 * (1 + AG * R ** (-a))
        eps = mp.mpf(10) ** -40

        def circ(rho):
            def g(phi):
                s, Dv, Dpv = self.D_polar(rho, phi)
                return Dpv / Dv * 1j * rho * mp.expj(phi)
            return g

        def lip(phi):
            def g(u):
                rho = mp.exp(u)
                s, Dv, Dpv = self.D_polar(rho, phi)
                return Dpv / Dv * rho * mp.expj(phi)
            return g
        phis = mp.linspace(-mp.pi, mp.pi, 33)
        us = [mp.log(eps)] + [mp.mpf(k) for k in range(int(mp.log(eps)) + 1,
                                                        int(mp.log(R)) + 1, 2)] + [mp.log(R)]
        I = mp.quad(circ(R), phis)                          # big circle, ccw
        I += -mp.quad(lip(mp.pi), us)                       # upper lip R -> eps
        I += -mp.quad(circ(eps), phis)                      # small circle, cw
        I += mp.quad(lip(-mp.pi), us)                       # lower lip eps -> R
        N = I / (2j * mp.pi)
        self.winding = N
        self.R_big = R
        self.bound_ok = bound_ok
        return N

    # ---- method A -------------------------------------------------------
    def x_load(self, t):
        if self.load == 'sine':
            return mp.im(self.F0 * mp.expj(self.w * t) / self.D(1j * self.w))
        return self.F0 / self.D(mp.mpf(0))

    def x_sys(self, t):
        return mp.fsum(self.F(s) * mp.exp(s * t) / self.Dp(s) for s in self.poles)

    def cut_points(self):
        real = [z for z in self.poles if mp.im(z) == 0]
        delta = min([mp.re(z) + self.beta for z in real] + [mp.mpf(1)])
        k0 = int(mp.floor(mp.log10(delta))) - 3
        pts = [mp.mpf(0)] + [mp.mpf(10) ** k for k in range(k0, 4)] + [mp.inf]
        return pts

    def cut_g(self, r):
        """F(s) Im[1/D(-beta-r+i0)] (upper lip), s = -beta - r."""
        s = -self.beta - r
        Dpl = (self.m * s * s + self.d * s
               + self.c0 * (1 - self.AG * r ** (-self.alpha) * mp.expjpi(-self.alpha)))
        return self.F(s) * mp.im(1 / Dpl)

    def x_cut_adaptive(self, t):
        """Adaptive tanh-sinh (mpmath.quad) version of the cut integral."""
        def g(r):
            return self.cut_g(r) * mp.exp((-self.beta - r) * t)
        v, err = mp.quad(g, self._cutpts, error=True, maxdegree=10)
        return -v / mp.pi, err / mp.pi

    def cut_setup(self, kmin=-40, kmax=10, n1=20, n2=30):
        """Fixed quadrature of the cut integral for all t: u = ln r, one
        Gauss-Legendre panel per decade r in [10^k, 10^(k+1)], k = kmin..kmax-1
        (the parts r < 1e-40 and r > 1e10 are far below 1e-30 relative).
        Two rules (n1, n2 nodes per decade) give an error estimate."""
        self._cutpts = self.cut_points()
        rules = []
        for n in (n1, n2):
            nodes = []
            L = mp.log(10)
            for k in range(kmin, kmax):
                a, b = k * L, (k + 1) * L
                for x, w in self._gl(n, a, b):
                    r = mp.exp(x)
                    nodes.append((-self.beta - r, w * r * self.cut_g(r)))
            rules.append(nodes)
        self._cutrules = rules

    _glcache = {}

    @classmethod
    def _gl(cls, n, a, b):
        """n-point Gauss-Legendre nodes/weights on [a, b] (Newton on P_n)."""
        if n not in cls._glcache:
            std = []
            with mp.workdps(mp.mp.dps + 15):
                for i in range(1, n + 1):
                    x = mp.cos(mp.pi * (i - mp.mpf(1) / 4) / (n + mp.mpf(1) / 2))
                    for _ in range(60):
                        p0, p1 = mp.mpf(1), x
                        for k in range(2, n + 1):
                            p0, p1 = p1, ((2 * k - 1) * x * p1 - (k - 1) * p0) / k
                        dp = n * (x * p1 - p0) / (x * x - 1)
                        dx = p1 / dp
                        x -= dx
                        if abs(dx) < mp.mpf(10) ** (-mp.mp.dps + 5):
                            break
                    p0, p1 = mp.mpf(1), x
                    for k in range(2, n + 1):
                        p0, p1 = p1, ((2 * k - 1) * x * p1 - (k - 1) * p0) / k
                    dp = n * (x * p1 - p0) / (x * x - 1)
                    std.append((x, 2 / ((1 - x * x) * dp * dp)))
            cls._glcache[n] = std
        return [((a + b) / 2 + (b - a) / 2 * x, (b - a) / 2 * w) for x, w in cls._glcache[n]]

    def x_cut(self, t):
        v = [-mp.fsum(h * mp.exp(s * t) for s, h in rule) / mp.pi for rule in self._cutrules]
        return v[1], abs(v[1] - v[0])

    def xA(self, t):
        xs = self.x_sys(t)
        xl = self.x_load(t)
        if self.exp_kernel:
            xc, ec = mp.mpf(0), mp.mpf(0)
        else:
            xc, ec = self.x_cut(t)
        return xl + mp.re(xs) + xc, dict(im_res=mp.im(xs), xl=xl, xc=xc, qerr=ec)

    # ---- exp kernel: ODE / matrix exponential -----------------------------
    def exp_poles(self):
        m, d, c0, b, A = self.m, self.d, self.c0, self.beta, self.A
        # (m s^2 + d s + c0)(s + b) - c0 A
        co = [m, m * b + d, d * b + c0, c0 * b - c0 * A]
        with mp.workdps(60):
            r = mp.polyroots(co, maxsteps=500, extraprec=200)
        poles = [mp.findroot(self.D, mp.mpc(z)) for z in r]
        poles = [mp.mpc(mp.re(z), 0) if abs(mp.im(z)) < 1e-25 else z for z in poles]
        poles.sort(key=lambda z: (float(mp.im(z)), float(mp.re(z))))
        self.poles = poles
        self.polydeg = 3
        self.min_offsheet_margin = None
        return poles

    def ode_setup(self):
        m, d, c0, b, A = self.m, self.d, self.c0, self.beta, self.A
        self.M = mp.matrix([[0, 1, 0],
                            [-c0 / m, -d / m, c0 * A / m],
                            [1, 0, -b]])
        bvec = mp.matrix([0, 1 / m, 0])
        Z = mp.lu_solve(1j * self.w * mp.eye(3) - self.M, bvec * self.F0)
        self.Zp = Z                       # y_p(t) = Im[Z e^{iwt}]
        self.yp0 = mp.matrix([mp.im(Z[i]) for i in range(3)])

    def xODE(self, t):
        E = mp.expm(self.M * t)
        y = E * self.yp0
        return mp.im(self.Zp[0] * mp.expj(self.w * t)) - y[0]


def dehoog_degree(tau):
    return int(40 + 0.6 * tau)


def run_case(c):
    mp.mp.dps = DPS
    t0 = time.time()
    M = Model(c)
    out = []
    P = out.append
    P('=' * 78)
    P('case %s' % M.name)
    P('  m=%s d=%s c0=%s A=%s alpha=%s beta=%s load=%s F0=%s%s' % (
        c['m'], c['d'], c['c0'], c['A'], c['alpha'], c['beta'], c['load'], c['F0'],
        (' omega=2*pi*%s=%s' % (c['fhz'], mp.nstr(M.w, 17))) if M.w else ''))
    P('  t in [0, %s] every %s  (%d rows)' % (c['t_end'], c['dt'], M.nt))
    P('  int R = A Gamma(alpha) beta^-alpha = %s  (< 1: %s)' % (mp.nstr(M.intR, 20), M.intR < 1))
    if M.exp_kernel:
        M.exp_poles()
        M.ode_setup()
        P('  system poles: roots of cubic (m s^2+d s+c0)(s+beta)-c0 A (no branch cut):')
    else:
        M.find_poles()
        N = M.winding_count()
        M.cut_setup()
        P('  system poles (principal sheet; polyroots of degree-%d polynomial in v=(s+beta)^(1/%d), '
          'polished by findroot):' % (M.polydeg, M.frac.denominator))
    for z in M.poles:
        P('     s = %s %+s i    |D(s)|/c0 = %s' % (mp.nstr(mp.re(z), 20), mp.nstr(mp.im(z), 20),
                                                  mp.nstr(abs(M.D(z)) / M.c0, 3)))
    if not M.exp_kernel:
        P('  argument principle on keyhole |s+beta|<=%s (eps=1e-40): N = %s  '
          '(|s+beta|>R zero-free bound holds: %s) -> %d zeros; polyroots gave %d' % (
              mp.nstr(M.R_big, 6), mp.nstr(N, 12), M.bound_ok, int(mp.nint(mp.re(N))), len(M.poles)))
        P('  smallest angular margin of off-sheet polynomial roots to the sheet boundary: %s rad'
          % mp.nstr(M.min_offsheet_margin, 4))
        real = [z for z in M.poles if mp.im(z) == 0]
        for z in real:
            P('  real pole distance from branch point -beta: %s' % mp.nstr(mp.re(z) + M.beta, 6))
    # --- method A on full grid
    xa, info = [], []
    for t in M.times:
        v, inf = M.xA(t)
        xa.append(v)
        info.append(inf)
    tA = time.time() - t0
    xmax = max(abs(v) for v in xa)
    P('  max|x| = %s' % mp.nstr(xmax, 17))
    if not M.exp_kernel:
        P('  pole polish: max |s_findroot - s_polyroots|/|s+beta| = %s'
          % mp.nstr(M.polish_shift, 3))
    P('  method A: x(0) = %s (should be 0; load+poles+cut cancel: load %s, cut %s)' % (
        mp.nstr(xa[0], 3), mp.nstr(info[0]['xl'], 6), mp.nstr(info[0]['xc'], 6)))
    P('  method A: max |Im(residue sum)| = %s, max |cut(30 GL nodes/decade) - cut(20)| = %s'
      % (mp.nstr(max(abs(i['im_res']) for i in info), 3), mp.nstr(max(i['qerr'] for i in info), 3)))
    if not M.exp_kernel:
        dq = []
        for k in (0, M.nt // 2, M.nt - 1):
            dq.append(abs(M.x_cut_adaptive(M.times[k])[0] - info[k]['xc']))
        P('  method A: cut integral, fixed Gauss-Legendre vs adaptive tanh-sinh mpmath.quad at '
          't=0, t_end/2, t_end: max diff = %s' % mp.nstr(max(dq), 3))
    # --- write CSV
    with open(os.path.join(HERE, M.name + '.csv'), 'w') as fh:
        fh.write('t,x\n')
        for t, v in zip(M.times, xa):
            # x(0) = 0 exactly (the computed value, ~1e-33, is reported above)
            fh.write('%s,%s\n' % (fmt(t), fmt(v) if t != 0 else '0.0'))
    # --- method B: de Hoog at every output time
    Om = max([abs(mp.im(z)) for z in M.poles] + ([M.w] if M.w else []))
    t1 = time.time()
    dB = []
    for t, v in list(zip(M.times, xa))[BSTRIDE::BSTRIDE]:
        deg = dehoog_degree(float(t * Om))
        xb = mp.invertlaplace(M.X, t, method='dehoog', degree=deg)
        dB.append(abs(xb - v))
    iB = max(range(len(dB)), key=lambda i: dB[i])
    tBmax = M.times[BSTRIDE * (iB + 1)]
    tend = M.times[-1]
    degc = dehoog_degree(float(tend * Om)) + 30
    xbc = mp.invertlaplace(M.X, tend, method='dehoog', degree=degc)
    tB = time.time() - t1
    P('  method B (de Hoog, degree 40+0.6*t*Omega, Omega=%s, %d times t=k*%d*dt): max|xA-xB| = %s '
      '(rel. to max|x|: %s) at t=%s' % (mp.nstr(Om, 6), len(dB), BSTRIDE, mp.nstr(dB[iB], 3),
                                        mp.nstr(dB[iB] / xmax, 3), mp.nstr(tBmax, 6)))
    P('           convergence at t_end with degree %d: |xA-xB| = %s' % (degc, mp.nstr(abs(xbc - xa[-1]), 3)))
    # --- method C: Talbot at small times
    dC, nC = [], 0
    step = max(1, (M.nt - 1) // 40)
    for k in range(step, M.nt, step):
        t = M.times[k]
        if t * Om > 60:
            break
        xc = mp.invertlaplace(M.X, t, method='talbot', degree=200)
        dC.append(abs(xc - xa[k]))
        tC = t
    if dC:
        P('  method C (Talbot, degree 200, %d times t<=%s): max|xA-xC| = %s (rel: %s)' % (
            len(dC), mp.nstr(tC, 4), mp.nstr(max(dC), 3), mp.nstr(max(dC) / xmax, 3)))
    # --- method D (ODE) for the exponential kernel
    if M.exp_kernel:
        dD = [abs(M.xODE(t) - v) for t, v in zip(M.times, xa)]
        P('  method D (3rd-order ODE, expm + variation of constants, all %d t): max|xA-xD| = %s '
          '(rel: %s)' % (len(dD), mp.nstr(max(dD), 3), mp.nstr(max(dD) / xmax, 3)))
    # --- steady state / static checks
    if M.load == 'sine':
        amp_res = abs(M.F0 / M.D(1j * M.w))
        Fw = M.AG * (M.beta - 1j * M.w) ** (-M.alpha)
        amp_formula = abs(M.F0 / (M.c0 * (1 - Fw) - M.m * M.w ** 2 - 1j * M.w * M.d))
        P('  steady state: amplitude of load-pole residue part |F0/D(i w)| = %s' % mp.nstr(amp_res, 17))
        P('                |F0/(c0(1-F(w)) - m w^2 - i w d)|            = %s  (rel diff %s)'
          % (mp.nstr(amp_formula, 17), mp.nstr(abs(amp_res - amp_formula) / amp_formula, 3)))
        # numerical: max |x_load| over the last forcing period equals amp_res
        T = 2 * mp.pi / M.w
        ts = mp.linspace(M.t_end - T, M.t_end, 2001)
        amp_num = max(abs(M.x_load(t)) for t in ts)
        P('                max|x_ss(t)| over last period (2001 samples)  = %s' % mp.nstr(amp_num, 12))
        trans = abs(xa[-1] - M.x_load(tend))
        P('  transient at t_end: |x - x_ss| = %s  (%s of amplitude)' % (
            mp.nstr(trans, 6), mp.nstr(trans / amp_res, 4)))
    else:
        xst = M.F0 / (M.c0 * (1 - M.intR))
        P('  static check: x(inf) = F0/(c0(1-intR)) = %s;  residue at s=0 F0/D(0) = %s;  '
          'x(t_end) = %s' % (mp.nstr(xst, 17), mp.nstr(M.x_load(0), 17), mp.nstr(xa[-1], 17)))
    P('  runtime: method A %.1f s, method B %.1f s, total %.1f s' % (tA, tB, time.time() - t0))
    txt = '\n'.join(out)
    print(txt, flush=True)
    return txt


COST = dict(sdof_a005_sine=2, sdof_paper_sine=5, sdof_damped_sine=4, sdof_exp_sine=3, sdof_rk_sine=2,
            sdof_rk_step=1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--jobs', type=int, default=1)
    ap.add_argument('--case', action='append')
    ap.add_argument('--summary', default='sdof_summary.txt')
    a = ap.parse_args()
    cases = [c for c in CASES if not a.case or c['name'] in a.case]
    t0 = time.time()
    if a.jobs > 1:
        import multiprocessing as mpc
        with mpc.Pool(a.jobs) as pool:
            order = sorted(range(len(cases)), key=lambda i: -COST.get(cases[i]['name'], 0))
            r2 = pool.map(run_case, [cases[i] for i in order], chunksize=1)
            res = [None] * len(cases)
            for i, r in zip(order, r2):
                res[i] = r
    else:
        res = [run_case(c) for c in cases]
    head = ['sdof_summary.txt -- generated by sdof_laplace.py (mpmath %s, dps %d), wall %.0f s'
            % (mp.__version__, DPS, time.time() - t0),
            'x in the CSVs is from method A (residues + branch-cut integral); differences are absolute',
            'unless marked rel (relative to max|x| of the case).']
    with open(os.path.join(HERE, a.summary), 'w') as fh:
        fh.write('\n'.join(head + res) + '\n')


if __name__ == '__main__':
    main()
