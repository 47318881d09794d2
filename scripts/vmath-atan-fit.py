#!/usr/bin/env python3
"""The coefficients of vm_atan_abs's polynomial (libmarschner/src/simd/vmath.h).

atan(r) = r - r z g(z), z = r^2, for |r| <= 7/16 (fdlibm's first breakpoint; the
reduced arguments of the other buckets are smaller): g(z) = (1 - atan(sqrt z) /
sqrt z) / z, fitted by a Chebyshev series of 12 terms on z in [0, 0.44^2] (a margin
past 7/16 for a comparison against a rounded threshold) and rounded to doubles.
Prints the coefficients and the fit's worst relative error in atan, in units of
2^-53. The constants atan(1/2), atan(1), atan(2), pi/2 as hi + lo pairs as well.
Needs mpmath (Debian python3-mpmath).
"""
import mpmath as mp

mp.mp.dps = 50
ZMAX = mp.mpf("0.44") ** 2


def g(z):
    if z == 0:
        return mp.mpf(1) / 3
    x = mp.sqrt(z)
    return (1 - mp.atan(x) / x) / z


coefficients = [float(c) for c in mp.chebyfit(g, [0, ZMAX], 12)[::-1]]
worst = 0
for i in range(4001):
    z = ZMAX * i / 4000
    x = mp.sqrt(z) if z > 0 else mp.mpf("1e-10")
    p = mp.mpf(0)
    for c in reversed(coefficients):
        p = p * z + mp.mpf(c)
    worst = max(worst, abs(x - x * z * p - mp.atan(x)) / mp.atan(x))
for k, c in enumerate(coefficients):
    print("c%d = %.17e" % (k, c))
print("worst relative error of the fit: %.3g * 2^-53" % float(worst * 2**53))
for name, value in (("atan(1/2)", mp.atan(mp.mpf(1) / 2)), ("atan(1)", mp.pi / 4),
                    ("atan(2)", mp.atan(2)), ("pi/2", mp.pi / 2)):
    hi = float(value)
    print("%-9s hi %.17e lo %.17e" % (name, hi, float(value - mp.mpf(hi))))
