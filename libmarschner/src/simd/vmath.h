/* Branch-free double-precision elementary functions for the vector kernels: each
 * is static inline, has no calls, no loops and no branches (only selects that the
 * compiler if-converts), so that a `#pragma omp simd` lane loop calling them
 * vectorises. Integer work is on the 64-bit pattern (shifts, and, or, add), which
 * SSE2 already has; no double <-> int64 conversion (AVX-512DQ only) is used.
 *
 * Accuracy, measured by tests/test_vmath.c against long double over dense and random
 * arguments of each domain, without and with FMA contraction (the bound it asserts
 * in brackets):
 *   vm_exp      all x               0.85 ulp [1]; 0 below -745.14, +inf above 709.78
 *   vm_expm1    all x               1.00 ulp [1] for x < 36; 1.24 ulp [1.3] above
 *                                   (2^k (1 + q) - 1 rounds twice)
 *   vm_log      x >= 0              0.84 ulp [1]; -inf at 0
 *   vm_log1p    x >= -1             0.77 ulp [1]
 *   vm_sincos   |x| <= 1e4          0.78 ulp [1]: Cody-Waite reduction by pi/2 in
 *                                   three parts, so that near multiples of pi/2 the
 *                                   result keeps its relative accuracy
 *   vm_asin     |x| <= 1            0.83 ulp [1]
 *   vm_acos     |x| <= 1            0.90 ulp [1]
 *   vm_atan     all x               0.88 ulp [1]
 *   vm_atan_abs atan(y / x) for y, x >= 0: 1.41 ulp [1.6] of the exact
 *                                   atan2(y, x): y / x rounds (half an ulp,
 *                                   one ulp of the result where atan drops a
 *                                   binade below the ratio's), as in libm's atan
 *                                   of a rounded y / x
 * The polynomials are fdlibm's (sin, cos, log, asin, acos), Taylor's (exp,
 * expm1, degree 13 on |r| <= ln2/2) and a Chebyshev fit on fdlibm's reduction
 * (atan). Square roots are sqrt(), which a file compiled
 * with -fno-math-errno turns into the vector instruction. NaN in gives NaN out.
 * Internal. */
#ifndef MARSCHNER_SIMD_VMATH_H
#define MARSCHNER_SIMD_VMATH_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#if defined(__GNUC__)
#define VM_INLINE static inline __attribute__((always_inline))
#else
#define VM_INLINE static inline
#endif

VM_INLINE uint64_t vm_bits(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

VM_INLINE double vm_double(uint64_t u)
{
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

/* 1.5 * 2^52: adding it rounds to an integer, held in the low mantissa bits. */
#define VM_SHIFTER 6755399441055744.0

/* 2^k for an integer-valued kd in [-1022, 1023], from its shifted pattern. */
VM_INLINE double vm_pow2_shifted(double kd_plus_shifter)
{
    return vm_double((vm_bits(kd_plus_shifter) << 52) + vm_bits(1.0));
}

/* rint(x) for |x| < 2^51, in round-to-nearest. */
VM_INLINE double vm_rint(double x) { return (x + VM_SHIFTER) - VM_SHIFTER; }

#define VM_LN2_HI 6.93147180369123816490e-01 /* 32 bits: k ln2_hi exact for |k| < 2^21 */
#define VM_LN2_LO 1.90821492927058770002e-10
#define VM_INV_LN2 1.44269504088896338700e+00

/* e^r - 1 - r for |r| <= ln2/2 + rounding: Taylor to r^13 (remainder < 2e-18 r). */
VM_INLINE double vm_expm1_tail(double r)
{
    double p = 1.0 / 6227020800.0;
    p = p * r + 1.0 / 479001600.0;
    p = p * r + 1.0 / 39916800.0;
    p = p * r + 1.0 / 3628800.0;
    p = p * r + 1.0 / 362880.0;
    p = p * r + 1.0 / 40320.0;
    p = p * r + 1.0 / 5040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    return p * (r * r);
}

/* Splits x = k ln2 + r: returns r_hi + r_lo, with k (as kd + VM_SHIFTER) out. */
VM_INLINE double vm_reduce_ln2(double x, double *k_shifted, double *r_lo)
{
    double ks = x * VM_INV_LN2 + VM_SHIFTER;
    double kd = ks - VM_SHIFTER;
    double hi = x - kd * VM_LN2_HI; /* exact */
    double lo = kd * VM_LN2_LO;
    double r = hi - lo;
    *r_lo = (hi - r) - lo;
    *k_shifted = ks;
    return r;
}

VM_INLINE double vm_exp(double x)
{
    /* Clamped so that k stays within two normal scalings; the clamp keeps NaN. */
    x = x < -1100.0 ? -1100.0 : x;
    x = x > 1100.0 ? 1100.0 : x;
    double ks, lo;
    double r = vm_reduce_ln2(x, &ks, &lo);
    double p = 1.0 + (r + (lo + vm_expm1_tail(r)));
    /* 2^k = 2^k1 2^k2 with k1 = rint(k/2): each factor normal, the product rounds
     * once into the subnormals or to 0, or overflows to inf. */
    double kd = ks - VM_SHIFTER;
    double k1s = kd * 0.5 + VM_SHIFTER;
    double k2s = (kd - (k1s - VM_SHIFTER)) + VM_SHIFTER;
    return p * vm_pow2_shifted(k1s) * vm_pow2_shifted(k2s);
}

VM_INLINE double vm_expm1(double x)
{
    x = x < -1100.0 ? -1100.0 : x;
    x = x > 1100.0 ? 1100.0 : x;
    double ks, lo;
    double r = vm_reduce_ln2(x, &ks, &lo);
    double kd = ks - VM_SHIFTER;
    /* q = e^(r + lo) - 1 = r + ql */
    double ql = lo + (vm_expm1_tail(r) + lo * r);
    double q = r + ql;
    /* e^x - 1 = 2^k q + (2^k - 1); k = 0 returns q itself (|x| <= ln2/2). Large k
     * scales in two steps as vm_exp. */
    double k1s = kd * 0.5 + VM_SHIFTER;
    double k2s = (kd - (k1s - VM_SHIFTER)) + VM_SHIFTER;
    double s1 = vm_pow2_shifted(k1s), s2 = vm_pow2_shifted(k2s);
    double big = (1.0 + (r + ql)) * s1 * s2 - 1.0;
    /* (2^k - 1) + 2^k r as a sum and its exact rounding (TwoSum), then 2^k ql: one
     * rounding of the result. 2^k - 1 is exact for |k| <= 53. */
    double sk = s1 * s2, a = sk - 1.0, b = sk * r;
    double sum = a + b, bv = sum - a, err = (a - (sum - bv)) + (b - bv);
    double mid = sum + (err + sk * ql);
    double res = kd == 0.0 ? q : mid;
    return kd > 52.0 ? big : res;
}

/* fdlibm's log(1 + f) kernel: k ln2 + log1p(f) for m = 1 + f in [sqrt(1/2), sqrt 2). */
VM_INLINE double vm_log_kernel(double f, double kd, double c)
{
    static const double Lg1 = 6.666666666666735130e-01, Lg2 = 3.999999999940941908e-01,
                        Lg3 = 2.857142874366239149e-01, Lg4 = 2.222219843214978396e-01,
                        Lg5 = 1.818357216161805012e-01, Lg6 = 1.531383769920937332e-01,
                        Lg7 = 1.479819860511658591e-01;
    double s = f / (2.0 + f);
    double z = s * s, w = z * z;
    double t1 = w * (Lg2 + w * (Lg4 + w * Lg6));
    double t2 = z * (Lg1 + w * (Lg3 + w * (Lg5 + w * Lg7)));
    double R = t2 + t1;
    double hfsq = 0.5 * f * f;
    /* c: the rounding of 1 + x (log1p), divided by 1 + x */
    return kd * VM_LN2_HI - ((hfsq - (s * (hfsq + R) + (kd * VM_LN2_LO + c))) - f);
}

/* Splits u > 0 (normal or subnormal) into 2^k m, m in [sqrt(1/2), sqrt 2): returns m,
 * k as a double. */
VM_INLINE double vm_split_exponent(double u, double *kd)
{
    int sub = u < 2.2250738585072014e-308;
    double v = sub ? u * 18014398509481984.0 : u; /* 2^54 */
    /* Offset by the pattern of sqrt(1/2): the top 12 bits of the difference are then
     * k (two's complement), and the rest m's pattern. */
    uint64_t b = vm_bits(v) - UINT64_C(0x3fe6a09e667f3bcd);
    uint64_t top = b & UINT64_C(0xfff0000000000000);
    uint64_t biased = (b + (UINT64_C(2048) << 52)) >> 52; /* k + 2048 */
    /* biased as a double, via the pattern of 2^52 + biased. */
    double ed = vm_double(biased | vm_bits(4503599627370496.0)) - 4503599627370496.0;
    *kd = ed - 2048.0 - (sub ? 54.0 : 0.0);
    return vm_double(vm_bits(v) - top);
}

VM_INLINE double vm_log(double x)
{
    double kd;
    double m = vm_split_exponent(x, &kd);
    double r = vm_log_kernel(m - 1.0, kd, 0.0);
    r = x == 0.0 ? -INFINITY : r;
    r = x < 0.0 ? NAN : r;
    r = x != x ? x : r;
    return x == INFINITY ? x : r;
}

VM_INLINE double vm_log1p(double x)
{
    double u = 1.0 + x;
    /* The rounding of u, relative to u: log1p(x) = log(u) + (x - (u - 1)) / u. */
    double c = (x - (u - 1.0)) / u;
    double kd;
    double m = vm_split_exponent(u, &kd);
    double r = vm_log_kernel(m - 1.0, kd, c);
    r = x == -1.0 ? -INFINITY : r;
    r = x < -1.0 ? NAN : r;
    r = x == INFINITY ? x : r;
    r = x != x ? x : r;
    return fabs(x) < 1e-300 ? x : r; /* keeps -0 and the tiny */
}

/* sin and cos of r_hi + r_lo, |r| <= pi/4: fdlibm's __kernel_sin and __kernel_cos. */
VM_INLINE double vm_kernel_sin(double x, double y)
{
    static const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                        S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                        S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
    double z = x * x, v = z * x;
    double r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}

VM_INLINE double vm_kernel_cos(double x, double y)
{
    static const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                        C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                        C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
    double z = x * x, w = z * z;
    double r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    double hz = 0.5 * z;
    w = 1.0 - hz;
    return w + (((1.0 - w) - hz) + (z * r - x * y));
}

/* Selects a if mask is all ones, b if it is 0, on the patterns. */
VM_INLINE double vm_select_bits(uint64_t mask, double a, double b)
{
    return vm_double((vm_bits(a) & mask) | (vm_bits(b) & ~mask));
}

/* sin x and cos x for |x| <= 1e4. */
VM_INLINE void vm_sincos(double x, double *s, double *c)
{
    /* pi/2 in three 33-bit parts and a tail: n P1, n P2, n P3 are exact. */
    static const double P1 = 1.57079632673412561417e+00, P2 = 6.07710050630396597660e-11,
                        P3 = 2.02226624871116645580e-21, P4 = 8.47842766036889956997e-32;
    double ns = x * 6.36619772367581382433e-01 + VM_SHIFTER;
    double n = ns - VM_SHIFTER;
    double r1 = x - n * P1; /* exact */
    double w2 = n * P2;
    double r2 = r1 - w2;
    double e2 = (r1 - r2) - w2; /* exact rounding of r2 (|w2| <= |r1| or r1 ~ w2) */
    double w3 = n * P3;
    double lo = e2 - (w3 + n * P4);
    double hi = r2 + lo;
    lo = lo - (hi - r2);
    double sr = vm_kernel_sin(hi, lo), cr = vm_kernel_cos(hi, lo);
    /* Quadrant n mod 4: odd swaps sin and cos; sin flips sign in 2, 3; cos in 1, 2. */
    uint64_t q = vm_bits(ns);
    uint64_t swap = (uint64_t)0 - (q & 1);
    double sv = vm_select_bits(swap, cr, sr), cv = vm_select_bits(swap, sr, cr);
    uint64_t s_sign = (q & 2) << 62, c_sign = ((q + 1) & 2) << 62;
    *s = vm_double(vm_bits(sv) ^ s_sign);
    *c = vm_double(vm_bits(cv) ^ c_sign);
}

VM_INLINE double vm_sin(double x)
{
    double s, c;
    vm_sincos(x, &s, &c);
    return s;
}

VM_INLINE double vm_cos(double x)
{
    double s, c;
    vm_sincos(x, &s, &c);
    return c;
}

/* fdlibm's rational R(t) with asin(x) = x + x R(x^2) for |x| <= 0.5. */
VM_INLINE double vm_asin_r(double t)
{
    static const double pS0 = 1.66666666666666657415e-01, pS1 = -3.25565818622400915405e-01,
                        pS2 = 2.01212532134862925881e-01, pS3 = -4.00555345006794114027e-02,
                        pS4 = 7.91534994289814532176e-04, pS5 = 3.47933107596021167570e-05,
                        qS1 = -2.40339491173441421878e+00, qS2 = 2.02094576023350569471e+00,
                        qS3 = -6.88283971605453293030e-01, qS4 = 7.70381505559019352791e-02;
    double p = t * (pS0 + t * (pS1 + t * (pS2 + t * (pS3 + t * (pS4 + t * pS5)))));
    double q = 1.0 + t * (qS1 + t * (qS2 + t * (qS3 + t * qS4)));
    return p / q;
}

#define VM_PIO2_HI 1.57079632679489655800e+00
#define VM_PIO2_LO 6.12323399573676603587e-17
#define VM_PIO4_HI 7.85398163397448278999e-01

/* s with its low 32 bits cleared: s^2 exact. */
VM_INLINE double vm_high_half(double s)
{
    return vm_double(vm_bits(s) & UINT64_C(0xffffffff00000000));
}

/* fdlibm's e_asin.c, every branch formed and the right one selected; one R for
 * both, of x^2 below 0.5 and of (1 - |x|) / 2 above. */
VM_INLINE double vm_asin(double x)
{
    double ax = fabs(x);
    int small_x = ax < 0.5;
    double t = (1.0 - ax) * 0.5; /* exact for ax >= 0.5 */
    double r = vm_asin_r(small_x ? x * x : t);
    double small = x + x * r;
    double s = sqrt(t);
    double near_one = VM_PIO2_HI - (2.0 * (s + s * r) - VM_PIO2_LO);
    /* 0.5 <= |x| < 0.975: s split in halves, so that pi/4 - s is formed exactly. */
    double df = vm_high_half(s);
    double den = s + df;
    double c_any = (t - df * df) / den; /* formed unconditionally: a select, no branch */
    double c = den > 0.0 ? c_any : 0.0; /* s = 0 at |x| = 1 */
    double p = 2.0 * s * r - (VM_PIO2_LO - 2.0 * c);
    double q = VM_PIO4_HI - 2.0 * df;
    double mid = VM_PIO4_HI - (p - q);
    double big = ax >= 0.975 ? near_one : mid;
    big = x < 0.0 ? -big : big;
    return small_x ? small : big;
}

/* fdlibm's e_acos.c, likewise. */
VM_INLINE double vm_acos(double x)
{
    int small_x = fabs(x) < 0.5;
    double t = (1.0 - fabs(x)) * 0.5;
    double r = vm_asin_r(small_x ? x * x : t);
    double small = VM_PIO2_HI - (x - (VM_PIO2_LO - x * r));
    double s = sqrt(t);
    double negative = 3.14159265358979311600e+00 - 2.0 * (s + (r * s - VM_PIO2_LO));
    double df = vm_high_half(s);
    double den = s + df;
    double c_any = (t - df * df) / den;
    double c = den > 0.0 ? c_any : 0.0;
    double positive = 2.0 * (df + (r * s + c));
    double big = x < 0.0 ? negative : positive;
    return small_x ? small : big;
}

/* atan(ay / ax) for ay, ax >= 0, not both 0, within [0, pi/2], with one division
 * and no rounded ratio: fdlibm's reduction, its argument formed from ay and ax.
 * With n = min, d = max of the two, t = n / d in [0, 1] falls in a bucket of
 * fdlibm's (below 7/16, below 11/16, to 1) where atan(t) = A + atan(r) for A = 0,
 * atan(1/2), atan(1) and r = n / d, (2n - d) / (2d + n), (n - d) / (n + d), whose
 * numerators are exact (Sterbenz); ay > ax takes pi/2 - atan(t) = (pi/2 - A) +
 * atan(-r). atan(r) = r - r z g(z), z = r^2, |r| <= 7/16: g a Chebyshev fit of 12
 * terms (scripts/vmath-atan-fit.py), within 0.032 * 2^-53 relative. The result is
 * H - ((r z g - L) - r), H + L the bucket's constant, as fdlibm sums it. */
VM_INLINE double vm_atan_abs(double ay, double ax)
{
    static const double c0 = 3.33333333333333315e-01, c1 = -1.99999999999993378e-01,
                        c2 = 1.42857142855507685e-01, c3 = -1.11111110952525322e-01,
                        c4 = 9.09090829387487337e-02, c5 = -7.69228396489174543e-02,
                        c6 = 6.66621648031712893e-02, c7 = -5.87668580681694544e-02,
                        c8 = 5.21496924554256114e-02, c9 = -4.48530688213079481e-02,
                        c10 = 3.29688068094143305e-02, c11 = -1.46158399382337583e-02;
    /* atan(1/2), atan(1) = pi/4, atan(2) = pi/2 - atan(1/2), pi/2 as hi + lo */
    static const double half_hi = 4.63647609000806094e-01, half_lo = 2.26987774529616871e-17,
                        one_hi = 7.85398163397448279e-01, one_lo = 3.06161699786838302e-17,
                        two_hi = 1.10714871779409041e+00, two_lo = 9.40447137356637941e-17;
    double swap = ay > ax ? 1.0 : 0.0; /* NaN: no swap, and NaN out */
    double n = swap != 0.0 ? ax : ay, d = swap != 0.0 ? ay : ax;
    /* Into [2^-900, 2^900] by a power of two (exact, the ratio unchanged), so that
     * 7/16 d does not underflow nor 2d + n overflow. */
    double scale = d < 0x1p-900 ? 0x1p200 : d > 0x1p900 ? 0x1p-200 : 1.0;
    n *= scale;
    d *= scale;
    /* The thresholds round (7/16 d, 11/16 d): a bucket's r may pass its bound by
     * an ulp's worth, within the fit's margin. */
    double mid = n >= 0.4375 * d ? 1.0 : 0.0, high = n >= 0.6875 * d ? 1.0 : 0.0;
    double num = high != 0.0 ? n - d : mid != 0.0 ? 2.0 * n - d : n;
    double den = high != 0.0 ? n + d : mid != 0.0 ? 2.0 * d + n : d;
    double r = num / den;
    r = swap != 0.0 ? -r : r;
    double hi_direct = mid != 0.0 ? half_hi : 0.0, lo_direct = mid != 0.0 ? half_lo : 0.0;
    double hi_swap = mid != 0.0 ? two_hi : VM_PIO2_HI, lo_swap = mid != 0.0 ? two_lo : VM_PIO2_LO;
    double hi = swap != 0.0 ? hi_swap : hi_direct, lo = swap != 0.0 ? lo_swap : lo_direct;
    hi = high != 0.0 ? one_hi : hi;
    lo = high != 0.0 ? one_lo : lo;
    double z = r * r;
    double g = c11;
    g = g * z + c10;
    g = g * z + c9;
    g = g * z + c8;
    g = g * z + c7;
    g = g * z + c6;
    g = g * z + c5;
    g = g * z + c4;
    g = g * z + c3;
    g = g * z + c2;
    g = g * z + c1;
    g = g * z + c0;
    return hi - ((r * (z * g) - lo) - r);
}

/* copysign(x, s) on the patterns. */
VM_INLINE double vm_copysign(double x, double s)
{
    const uint64_t sign = UINT64_C(0x8000000000000000);
    return vm_double((vm_bits(x) & ~sign) | (vm_bits(s) & sign));
}

/* atan over all x: atan(|x| / 1), with x beyond 1 as 1 / |x| (the swap above). */
VM_INLINE double vm_atan(double x) { return vm_copysign(vm_atan_abs(fabs(x), 1.0), x); }

#endif /* MARSCHNER_SIMD_VMATH_H */
