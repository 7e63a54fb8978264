#!/usr/bin/env python3
"""Derive the exact least-squares analysis filter of the quadratic B-spline (the filter the
published 32 taps of Cook & DeRose 2005 truncate) and print it as Rust constants.

The fine space is spanned by phi(x - k), the coarse one by phi(x/2 - i) = sum_j p[j - 2i]
phi(x - j) with p[-2..2] = 1/4, 3/4, 3/4, 1/4 (the refinement/upsample filter). For fine
coefficients x, the L2-orthogonal projection onto the coarse space has coefficients
c = (U^T G U)^-1 U^T G x, where G is the Gram matrix of the fine basis (the B-spline
autocorrelation 1/120, 13/60, 11/20, 13/60, 1/120) and U the upsample matrix. That is the
Gram system of phi(x) against phi(2x - i) (up to the scale of the variable). The analysis
taps are a[j] = D[i, 2i + j] with D = (U^T G U)^-1 U^T G, on a periodic grid long enough that
the wrap-around is far below f32 precision (the taps decay by about 0.43 every two steps).

With `--constrained R` it also prints the best filter of radius R in the same least-squares
sense: for white-noise coefficients x, the residual x - U D x should have no component in the
coarse space; that component is U (D_exact - D) x, whose expected squared L2 norm is
d^T Q d for d = a_exact - a, with Q[j, k] = (U^T G U)[(k - j) / 2] when k - j is even and 0
otherwise. Minimising over taps supported on [-R, R) gives Q_SS a = (Q a_exact)_S.

Usage: python3 docs/exact_taps.py [radius] [--constrained R]   (mpmath, 40 significant digits)
"""
import argparse
from mpmath import mp, mpf, matrix, lu_solve

mp.dps = 40
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("radius", type=int, nargs="?", default=32, help="radius of the printed taps")
parser.add_argument("--constrained", type=int, metavar="R", default=0,
                    help="also print the best filter of radius R")
ARGS = parser.parse_args()
RADIUS, CONSTRAINED = ARGS.radius, ARGS.constrained
N = 256  # fine periodic grid; coarse grid N/2
H = N // 2

g = {0: mpf(11) / 20, 1: mpf(13) / 60, -1: mpf(13) / 60, 2: mpf(1) / 120, -2: mpf(1) / 120}
p = {-2: mpf(1) / 4, -1: mpf(3) / 4, 0: mpf(3) / 4, 1: mpf(1) / 4}


def G(i, j):
    d = (i - j) % N
    if d > N // 2:
        d -= N
    return g.get(d, mpf(0))


def U(i, k):
    d = (i - 2 * k) % N
    if d > N // 2:
        d -= N
    return p.get(d, mpf(0))


# U^T G: (H x N); only a few non-zeros per row.
UtG = [[mpf(0)] * N for _ in range(H)]
for k in range(H):
    for i in range(N):
        u = U(i, k)
        if u == 0:
            continue
        for j in range(i - 2, i + 3):
            UtG[k][j % N] += u * G(i, j % N)
# M = U^T G U (H x H, symmetric circulant).
M = matrix(H, H)
for k in range(H):
    for l in range(H):
        s = mpf(0)
        for j in range(N):
            if UtG[k][j] != 0:
                s += UtG[k][j] * U(j, l)
        M[k, l] = s

# Row `centre` of M^-1 (M is symmetric), then the taps a[j] = (M^-1 U^T G)[centre, 2 centre + j].
centre = H // 2
e = matrix(H, 1)
e[centre] = 1
y = lu_solve(M, e)
row = [sum(y[k] * UtG[k][j] for k in range(H)) for j in range(N)]
taps = [row[(2 * centre + j) % N] for j in range(-RADIUS, RADIUS)]

print(f"// coarse Gram rows: {[mp.nstr(M[centre, (centre + d) % H], 12) for d in range(-2, 3)]}")
print(f"// sum of all {N} taps: {mp.nstr(sum(row), 30)}")
print(f"// sum of the {2 * RADIUS} taps printed: {mp.nstr(sum(taps), 30)}")
for j, a in zip(range(-RADIUS, RADIUS), taps):
    print(f"a[{j:3}] = {mp.nstr(a, 25)}")

if CONSTRAINED:
    R = CONSTRAINED
    full = {j: row[(2 * centre + j) % N] for j in range(-N // 4, N // 4)}
    coarse_gram = {d: M[centre, (centre + d) % H] for d in range(-2, 3)}

    def q(j, k):
        d = k - j
        return coarse_gram.get(d // 2, mpf(0)) if d % 2 == 0 else mpf(0)

    support = list(range(-R, R))
    A = matrix(len(support), len(support))
    b = matrix(len(support), 1)
    for r_, j in enumerate(support):
        b[r_] = sum(q(j, k) * full[k] for k in full)
        for c_, k in enumerate(support):
            A[r_, c_] = q(j, k)
    best = lu_solve(A, b)
    print(f"// constrained least-squares taps, radius {R}, sum {mp.nstr(sum(best), 12)}:")
    print(", ".join(mp.nstr(v, 12) for v in best))
