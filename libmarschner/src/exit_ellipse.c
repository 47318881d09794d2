/* The exact 2D trace of an elliptical cross section (exit_ellipse.h): the path
 * and its slope dphi/ds by forward differentiation along the trace, the map on a
 * grid over s, its turning points (caustics) and its roots on every monotone
 * piece, bracketed and refined by Newton kept inside the bracket. */
#include <float.h>
#include <math.h>

#include "exit_ellipse.h"
#include "numeric.h"

/* A value and its derivative with respect to s. */
typedef struct dual {
    double v, d;
} dual;

typedef struct dvec {
    dual x, y;
} dvec;

static dual dadd(dual a, dual b) { return (dual){a.v + b.v, a.d + b.d}; }
static dual dsub(dual a, dual b) { return (dual){a.v - b.v, a.d - b.d}; }
static dual dmul(dual a, dual b) { return (dual){a.v * b.v, a.d * b.v + a.v * b.d}; }
static dual dscale(dual a, double k) { return (dual){a.v * k, a.d * k}; }
static dual ddiv(dual a, dual b)
{
    double inv = 1.0 / b.v, q = a.v * inv;
    return (dual){q, (a.d - q * b.d) * inv};
}
static dual dsqrt(dual a)
{
    double r = sqrt(a.v);
    return (dual){r, r > 0.0 ? 0.5 * a.d / r : 0.0};
}
static dual vdot(dvec a, dvec b) { return dadd(dmul(a.x, b.x), dmul(a.y, b.y)); }
/* a + k b */
static dvec vaxpy(dvec a, dual k, dvec b) { return (dvec){dadd(a.x, dmul(k, b.x)), dadd(a.y, dmul(k, b.y))}; }
static dvec vscale(dvec a, dual k) { return (dvec){dmul(a.x, k), dmul(a.y, k)}; }
/* a / |a|: 1/sqrt(a.a) and its derivative -(1/2) (a.a)^(-3/2) d(a.a), one division. */
static dvec vunit(dvec a)
{
    dual n2 = vdot(a, a);
    double inv = 1.0 / sqrt(n2.v);
    return vscale(a, (dual){inv, -0.5 * inv * inv * inv * n2.d});
}

void ellipse_axes(double a, double *major, double *minor)
{
    *major = 1.0 / sqrt(a);
    *minor = sqrt(a);
}

double ellipse_r(const refraction *r, double A, double B, double phi_i, double phi, double gap)
{
    /* In the light's frame a normal at angle n reflects towards phi = 2n, so the
     * normal sits at phi_i + phi/2 from the major axis (rho has period pi). */
    double nu = phi_i + 0.5 * phi;
    double cn = cos(nu), sn = sin(nu);
    double q = A * A * cn * cn + B * B * sn * sn;
    double rho = A * A * B * B / (q * sqrt(q));
    double ci = cos(phi_i), si = sin(phi_i);
    double half_width = sqrt(B * B * ci * ci + A * A * si * si);
    double cos_gi = sin(0.5 * gap);
    double f, tf;
    fresnel(r, cos_gi, refraction_cos_gamma_t(r, cos_gi), &f, &tf);
    return f * rho * cos_gi / (4.0 * half_width);
}

/* The outward unit normal at a point of the ellipse. */
static dvec normal_at(const ellipse_map *m, dvec q)
{
    dvec g = {dscale(q.x, 1.0 / (m->A * m->A)), dscale(q.y, 1.0 / (m->B * m->B))};
    return vunit(g);
}

/* From surface point q along the inward unit direction d to the far side. */
static dual chord(const ellipse_map *m, dvec q, dvec d)
{
    /* Scaled to the unit circle, |X + L D| = 1 with |X| = 1: L = -2 X.D / D.D. */
    dvec xs = {dscale(q.x, 1.0 / m->A), dscale(q.y, 1.0 / m->B)};
    dvec ds = {dscale(d.x, 1.0 / m->A), dscale(d.y, 1.0 / m->B)};
    return dscale(ddiv(vdot(xs, ds), vdot(ds, ds)), -2.0);
}

/* The internal Fresnel factor F at internal cosine c, given the tangential part's
 * squared length t2 = sin^2 inside: by Stokes the external one at the angle that
 * refracts to it; 1 past the critical angle. */
static void fresnel_inside(const refraction *r, double c, double t2, double *f, double *tf)
{
    double x = r->inv_eta_prime;
    double s2 = t2 / (x * x); /* sin^2 outside = eta'^2 sin^2 inside */
    if (s2 >= 1.0) {
        *f = 1.0;
        *tf = 0.0;
        return;
    }
    fresnel(r, sqrt((1.0 - s2)), c, f, tf);
}

/* The trace; with_surface = 0 leaves out the Fresnel factors (surface = 0), which
 * the grid and the refinements do not need. */
static void trace(const ellipse_map *m, double s, ellipse_path *out, int with_surface)
{
    const refraction *r = m->r;
    double x = r->inv_eta_prime;
    double t = m->t0 + s, ct = cos(t), st = sin(t);
    dvec q = {{m->A * ct, -m->A * st}, {m->B * st, m->B * ct}};
    dvec n = normal_at(m, q);
    dvec d = {{-m->wx, 0.0}, {-m->wy, 0.0}};
    /* Entry: d = tangential + normal parts; inside, the tangential part scales by
     * 1/eta' and the normal part makes the direction unit. */
    dual c = dscale(vdot(d, n), -1.0);
    dvec tan_part = vaxpy(d, c, n);
    dual sin2 = dscale(vdot(tan_part, tan_part), x * x);
    dual cos_in = dsqrt(dsub((dual){1.0, 0.0}, sin2));
    d = vaxpy(vscale(tan_part, (dual){x, 0.0}), dscale(cos_in, -1.0), n);
    out->cos_s = cos(s);
    double cos_gi = fmax(c.v, 0.0), f = 0.0, tf = 0.0;
    if (with_surface) fresnel(r, cos_gi, refraction_cos_gamma_t(r, cos_gi), &f, &tf);
    out->surface = tf;
    out->length = 0.0;
    for (int k = 0; k < m->p; ++k) {
        dual len = chord(m, q, d);
        /* A grazing chord can round a few ulp below 0 (eta near 1): absorption takes
         * it as 0, where -sigma_a L with sigma_a = inf would be +inf. */
        out->length += fmax(len.v, 0.0);
        q = vaxpy(q, len, d);
        n = normal_at(m, q);
        c = vdot(d, n); /* cos of the internal angle, > 0 */
        tan_part = vaxpy(d, dscale(c, -1.0), n);
        if (with_surface) fresnel_inside(r, c.v, vdot(tan_part, tan_part).v, &f, &tf);
        if (k + 1 < m->p) { /* reflect: d - 2 (d.n) n */
            out->surface *= f;
            d = vaxpy(d, dscale(c, -2.0), n);
        } else {
            out->surface *= tf;
        }
    }
    /* Leave: the tangential part scales by eta'. */
    dual sin2_out = dscale(vdot(tan_part, tan_part), 1.0 / (x * x));
    /* A path that entered grazing leaves grazing (exactly so on a circle): within
     * rounding of sin = 1 it leaves, past that it is totally reflected. */
    out->excess = sin2_out.v - 1.0;
    if (sin2_out.v >= 1.0 && sin2_out.v <= 1.0 + 64.0 * DBL_EPSILON) sin2_out.v = 1.0;
    if (!(sin2_out.v <= 1.0)) {
        out->ok = 0;
        out->phi = out->slope = out->surface = 0.0;
        return;
    }
    dual cos_out = dsqrt(dsub((dual){1.0, 0.0}, sin2_out));
    dvec o = vaxpy(vscale(tan_part, (dual){1.0 / x, 0.0}), cos_out, n);
    out->ok = 1;
    out->phi = wrap_angle(atan2(o.y.v, o.x.v) - m->phi_in);
    out->slope = (o.x.v * o.y.d - o.y.v * o.x.d) / (o.x.v * o.x.v + o.y.v * o.y.v);
}

void ellipse_trace(const ellipse_map *m, double s, ellipse_path *out) { trace(m, s, out, 1); }

/* ---- The p >= 3 paths' power (the residual lobe) --------------------------- */

/* One path entering at s, followed chord by chord: adds to acc, per channel,
 * weight times the power that leaves after its third chord or later (and to trt what
 * leaves after its second, the bare TRT lobe's), each internal
 * hit reflecting F (1 past the critical angle) and transmitting 1 - F. What is still
 * inside after ELLIPSE_RESIDUAL_CHORDS chords (a whispering-gallery orbit of total
 * internal reflection) leaves sooner or later where nothing absorbs, and is
 * absorbed otherwise. */
static void residual_path(const ellipse_map *m, double s, double weight, int residual,
                          const double sigma_a[3], double acc[3], double d_acc[3],
                          double trt[3], double d_trt[3])
{
    const refraction *r = m->r;
    double x = r->inv_eta_prime, t = m->t0 + s;
    double qx = m->A * cos(t), qy = m->B * sin(t);
    /* The normal's length by sqrt, not hypot: nx, ny are of order 1/B <= 2^(1/4)
     * here, nothing to overflow (hypot's care was 15 % of making a cubic ellipse). */
    double nx = qx / (m->A * m->A), ny = qy / (m->B * m->B), nn = 1.0 / sqrt(nx * nx + ny * ny);
    nx *= nn, ny *= nn;
    double dx = -m->wx, dy = -m->wy;
    double c = -(dx * nx + dy * ny), tx = dx + c * nx, ty = dy + c * ny;
    double cos_in = sqrt(fmax(0.0, 1.0 - x * x * (tx * tx + ty * ty)));
    dx = x * tx - cos_in * nx, dy = x * ty - cos_in * ny;
    double cos_gi = fmax(c, 0.0), f, tf;
    fresnel(r, cos_gi, refraction_cos_gamma_t(r, cos_gi), &f, &tf);
    double inside = tf, length = 0.0, leave_sum = 0.0;
    double sigma_least = fmin(fmin(sigma_a[0], sigma_a[1]), sigma_a[2]);
    for (int k = 1; k <= ELLIPSE_RESIDUAL_CHORDS; ++k) {
        /* The chord to the far side: |X + L D| = 1 in coordinates scaled to the
         * unit circle (chord() above, without the derivative). */
        double xs = qx / m->A, ys = qy / m->B, ex = dx / m->A, ey = dy / m->B;
        double len = fmax(0.0, -2.0 * (xs * ex + ys * ey) / (ex * ex + ey * ey));
        length += len;
        qx += len * dx, qy += len * dy;
        nx = qx / (m->A * m->A), ny = qy / (m->B * m->B), nn = 1.0 / sqrt(nx * nx + ny * ny);
        nx *= nn, ny *= nn;
        c = dx * nx + dy * ny;
        tx = dx - c * nx, ty = dy - c * ny;
        fresnel_inside(r, fabs(c), tx * tx + ty * ty, &f, &tf);
        double path = length / r->cos_theta_t, strongest = 0.0;
        if (tf > 0.0) {
            for (int ch = 0; ch < 3; ++ch) {
                double tau = path > 0.0 ? sigma_a[ch] * path : 0.0;
                double kept = inside * exp(-tau);
                if (k == 2) {
                    trt[ch] += weight * kept * tf;
                    d_trt[ch] -= path * weight * kept * tf;
                }
                if (k >= 3) {
                    acc[ch] += weight * kept * tf;
                    d_acc[ch] -= path * weight * kept * tf; /* d/dsigma_a of exp(-sigma_a L) */
                }
                strongest = fmax(strongest, kept * f);
            }
        } else {
            /* total internal reflection (most chords of the longest paths): nothing
             * leaves, and the strongest channel is the least absorbing one */
            double tau = path > 0.0 ? sigma_least * path : 0.0;
            strongest = inside * exp(-tau) * f;
        }
        if (k == 2 && !residual) return; /* the TRT power alone is wanted */
        inside *= f;
        leave_sum += tf;
        if (strongest < 1e-17) return; /* below any channel's rounding */
        dx -= 2.0 * c * nx, dy -= 2.0 * c * ny;
    }
    /* What is still inside leaves at the path's mean rate per chord l, against its
     * mean absorption per chord 1 - T: the share l / (l + 1 - T), 1 where nothing
     * absorbs and continuous in sigma_a. */
    double per_chord = length / r->cos_theta_t / ELLIPSE_RESIDUAL_CHORDS;
    double l = leave_sum / ELLIPSE_RESIDUAL_CHORDS;
    double path = per_chord * ELLIPSE_RESIDUAL_CHORDS;
    for (int ch = 0; ch < 3; ++ch) {
        double tau = per_chord > 0.0 ? sigma_a[ch] * per_chord : 0.0;
        double absorbed = -expm1(-tau), kept = inside * exp(-tau * ELLIPSE_RESIDUAL_CHORDS);
        double denom = l + absorbed, share = denom > 0.0 ? l / denom : 1.0;
        acc[ch] += weight * kept * share;
        /* d/dsigma_a: -L kept share + kept d share, d share = -l c e^{-tau} / denom^2 */
        double d_share = denom > 0.0 ? -l * per_chord * (1.0 - absorbed) / (denom * denom) : 0.0;
        d_acc[ch] += weight * kept * (d_share - path * share);
    }
}

void ellipse_residual(const refraction *r, double A, double B, double phi_i, int residual,
                      const double sigma_a[3], double out[3], double d_out[3], double trt[3],
                      double d_trt[3])
{
    /* Gauss-Legendre, 8 nodes on each of 16 panels of s in [-pi/2, pi/2] (measured
     * against 4096 trapezoids in test_ellipse_energy). */
    static const double x8[4] = {0.18343464249564980494, 0.52553240991632898582,
                                 0.79666647741362673959, 0.96028985649753623168};
    static const double w8[4] = {0.36268378337836198297, 0.31370664587788728734,
                                 0.22238103445337447054, 0.10122853629037625915};
    ellipse_map m;
    m.r = r;
    m.p = 3;
    m.A = A;
    m.B = B;
    m.wx = cos(phi_i);
    m.wy = sin(phi_i);
    m.phi_in = atan2(m.wy, m.wx);
    m.t0 = atan2(A * m.wy, B * m.wx);
    out[0] = out[1] = out[2] = 0.0;
    d_out[0] = d_out[1] = d_out[2] = 0.0;
    trt[0] = trt[1] = trt[2] = 0.0;
    d_trt[0] = d_trt[1] = d_trt[2] = 0.0;
    const int panels = 16;
    double half = 0.5 * MARSCHNER_PI / panels;
    for (int k = 0; k < panels; ++k) {
        double mid = -MARSCHNER_HALF_PI + (2 * k + 1) * half;
        for (int j = 0; j < 4; ++j)
            for (int sign = -1; sign <= 1; sign += 2) {
                double s = mid + sign * half * x8[j];
                /* per intercepted power: (1/2) cos s ds, the circle's (1/2) dh */
                residual_path(&m, s, 0.5 * cos(s) * half * w8[j], residual, sigma_a, out, d_out,
                              trt, d_trt);
            }
    }
}

/* The zero of f between a and b, whose values fa, fb differ in sign: Illinois'
 * regula falsi (an end kept twice has its value halved), to |b - a| <= tol.
 * Returns the end on a's side (keep_a) or the end nearer the zero. */
static double illinois(const ellipse_map *m, double (*f)(const ellipse_map *, double), double a,
                       double b, double fa, double fb, double tol, int keep_a)
{
    int kept = 0; /* +1: a was kept last time, -1: b */
    for (int iter = 0; iter < 100 && fabs(b - a) > tol; ++iter) {
        double s = b - fb * (b - a) / (fb - fa);
        if (!(s > fmin(a, b) && s < fmax(a, b))) s = 0.5 * (a + b);
        double fs = f(m, s);
        if (fs == 0.0) return s;
        if ((fs < 0.0) == (fb < 0.0)) {
            b = s;
            fb = fs;
            if (kept == 1) fa *= 0.5;
            kept = 1;
        } else {
            a = s;
            fa = fs;
            if (kept == -1) fb *= 0.5;
            kept = -1;
        }
    }
    return keep_a || fabs(fa) <= fabs(fb) ? a : b;
}

static double slope_of(const ellipse_map *m, double s)
{
    ellipse_path path;
    trace(m, s, &path, 0);
    return path.slope;
}

static double excess_of(const ellipse_map *m, double s)
{
    ellipse_path path;
    trace(m, s, &path, 0);
    return path.excess;
}

/* The zero of dphi/ds between a and b, whose slopes fa, fb differ in sign. */
static double turning_point(const ellipse_map *m, double a, double b, double fa, double fb)
{
    return illinois(m, slope_of, a, b, fa, fb, 1e-12, 0);
}

/* d2phi/ds2 at s, a central difference of the exact slope. */
static double second_derivative(const ellipse_map *m, double s)
{
    const double step = 1e-5;
    return (slope_of(m, s + step) - slope_of(m, s - step)) / (2.0 * step);
}

/* |d2phi/d(h/R)^2| at a turning point s: d2phi/ds2 / cos^2 s, the first by a
 * central difference of the exact slope. */
static double curvature_at(const ellipse_map *m, double s)
{
    double c = cos(s);
    return fabs(second_derivative(m, s)) / (c * c);
}

static void add_caustic(ellipse_map *m, double s)
{
    if (m->n_caustics >= ELLIPSE_MAX_CAUSTICS) return;
    ellipse_path path;
    trace(m, s, &path, 0);
    ellipse_caustic *c = &m->caustic[m->n_caustics++];
    c->s = s;
    c->phi = path.phi;
    c->curvature = curvature_at(m, s);
}

/* Where leaving stops between s_ok (a path leaves) and s_bad (it is totally
 * reflected): the zero of the exit's sin^2 - 1, kept on the side that leaves.
 * Writes phi there into *phi. */
static double leaving_edge(const ellipse_map *m, double s_ok, double s_bad, double *phi)
{
    double s = illinois(m, excess_of, s_ok, s_bad, excess_of(m, s_ok), excess_of(m, s_bad), 1e-13, 1);
    ellipse_path path;
    trace(m, s, &path, 0);
    *phi = path.phi;
    return s;
}

/* d/ds of (dphi/ds) / cos s, times cos^2 s: phi'' cos s + phi' sin s. */
static double flatness_slope(const ellipse_map *m, double s)
{
    return second_derivative(m, s) * cos(s) + slope_of(m, s) * sin(s);
}

/* The least |dphi/d(h/R)| within a grid step of s0 (where the glints sit once
 * the caustics have merged): the zero of its derivative there, by bisection with
 * secant steps, so that it moves smoothly with the fiber's parameters; s0 itself
 * if the grid step holds no such zero. */
static double flattest(const ellipse_map *m, double s0)
{
    double h = MARSCHNER_PI / (m->n - 1);
    double fa = flatness_slope(m, s0 - h), fb = flatness_slope(m, s0 + h);
    if ((fa < 0.0) == (fb < 0.0)) return s0;
    return illinois(m, flatness_slope, s0 - h, s0 + h, fa, fb, 1e-11, 0);
}

void ellipse_map_init(ellipse_map *m, const refraction *r, int p, double A, double B,
                      double phi_i)
{
    m->r = r;
    m->p = p;
    m->A = A;
    m->B = B;
    m->wx = cos(phi_i);
    m->wy = sin(phi_i);
    m->phi_in = atan2(m->wy, m->wx);
    /* TRT of a flatter ellipse (a < 0.8) has narrower windows of paths that leave. */
    m->n = p == 1 || B * B >= 0.8 ? ELLIPSE_GRID_TT : ELLIPSE_GRID;
    /* n(t).omega = B cos t wx + A sin t wy = R cos(t - t0). */
    m->t0 = atan2(A * m->wy, B * m->wx);
    m->n_caustics = 0;
    int prev = -1;
    double best = HUGE_VAL;
    m->min_slope_s = 0.0;
    for (int j = 0; j < m->n; ++j) {
        ellipse_path path;
        double s = -MARSCHNER_HALF_PI + MARSCHNER_PI * j / (m->n - 1);
        trace(m, s, &path, 0);
        m->s[j] = s;
        m->ok[j] = path.ok;
        m->slope[j] = path.slope;
        /* Unwrapped along the grid: neighbours differ by less than pi. */
        m->phi[j] = prev >= 0 && prev == j - 1 ? m->phi[prev] + wrap_angle(path.phi - m->phi[prev])
                                              : path.phi;
        if (j > 0 && m->ok[j - 1] != path.ok) {
            int left_ok = m->ok[j - 1];
            double phi_e, ref = left_ok ? m->phi[j - 1] : 0.0;
            m->edge_s[j - 1] = left_ok ? leaving_edge(m, m->s[j - 1], s, &phi_e)
                                       : leaving_edge(m, s, m->s[j - 1], &phi_e);
            if (!left_ok) ref = m->phi[j] = path.phi;
            m->edge_phi[j - 1] = ref + wrap_angle(phi_e - ref);
        }
        if (!path.ok) continue;
        if (prev == j - 1 && prev >= 0 && (m->slope[prev] < 0.0) != (path.slope < 0.0))
            add_caustic(m, turning_point(m, m->s[prev], s, m->slope[prev], path.slope));
        prev = j;
    }
    /* The flattest grid point, least |dphi/d(h/R)| = |dphi/ds| / cos s, inside a
     * piece that leaves (both neighbours too). */
    for (int j = 1; j + 1 < m->n; ++j)
        if (m->ok[j - 1] && m->ok[j] && m->ok[j + 1] && fabs(m->slope[j]) / cos(m->s[j]) < best) {
            best = fabs(m->slope[j]) / cos(m->s[j]);
            m->min_slope_s = m->s[j];
        }
    if (m->n_caustics == 0) {
        /* Two turning points closer than a grid step (a pair about to merge) hide
         * from the grid: the slope at the flattest point then has the other sign. */
        double s = m->min_slope_s, h = MARSCHNER_PI / (m->n - 1);
        double flat = flattest(m, s);
        ellipse_path lo, mid, hi;
        trace(m, s - h, &lo, 0);
        trace(m, flat, &mid, 0);
        trace(m, s + h, &hi, 0);
        m->min_slope_s = flat;
        if (lo.ok && mid.ok && hi.ok && (mid.slope < 0.0) != (lo.slope < 0.0) &&
            (mid.slope < 0.0) != (hi.slope < 0.0)) {
            add_caustic(m, turning_point(m, s - h, flat, lo.slope, mid.slope));
            add_caustic(m, turning_point(m, flat, s + h, mid.slope, hi.slope));
        }
    }
}

/* The root s in [a, b] of phi(s) = target on a monotone piece whose unwrapped end
 * values are va, vb: Newton kept inside the bracket, bisection where it would leave. */
static double solve_piece(const ellipse_map *m, double a, double b, double va, double vb,
                          double target, ellipse_path *path)
{
    double fa = va - target, a0 = a, b0 = b;
    double s = va == vb ? 0.5 * (a + b) : a + (b - a) * (target - va) / (vb - va);
    for (int iter = 0; iter < 60; ++iter) {
        trace(m, s, path, 0);
        /* Unwrapped against the chord between the piece's ends. */
        double ref = va + (vb - va) * (s - a0) / (b0 - a0);
        double f = ref + wrap_angle(path->phi - ref) - target;
        if (f == 0.0) break;
        if ((f < 0.0) == (fa < 0.0)) {
            a = s;
            fa = f;
        } else {
            b = s;
        }
        double next = path->slope != 0.0 ? s - f / path->slope : 0.5 * (a + b);
        int newton = next > a && next < b;
        if (!newton) next = 0.5 * (a + b);
        double step = fabs(next - s);
        s = next;
        if ((newton && step <= 1e-11) || b - a <= 4.0 * DBL_EPSILON) break;
    }
    ellipse_trace(m, s, path);
    return s;
}

/* Roots on the piece [a, b] with unwrapped end values va, vb (b excluded). */
static int piece_roots(const ellipse_map *m, double a, double b, double va, double vb,
                       double phi, ellipse_path *paths, double *s_roots, int n)
{
    double lo = fmin(va, vb), hi = fmax(va, vb);
    int k0 = (int)ceil((lo - phi) / MARSCHNER_TWO_PI), k1 = (int)floor((hi - phi) / MARSCHNER_TWO_PI);
    for (int k = k0; k <= k1 && n < ELLIPSE_MAX_ROOTS; ++k) {
        double target = phi + k * MARSCHNER_TWO_PI;
        if (target == vb) continue; /* the next piece's start */
        s_roots[n] = solve_piece(m, a, b, va, vb, target, &paths[n]);
        if (paths[n].ok) ++n;
    }
    return n;
}

int ellipse_map_roots(const ellipse_map *m, double phi, ellipse_path paths[ELLIPSE_MAX_ROOTS],
                      double s_roots[ELLIPSE_MAX_ROOTS])
{
    int n = 0, c = 0;
    for (int j = 0; j + 1 < m->n; ++j) {
        if (!m->ok[j] && !m->ok[j + 1]) continue; /* no path leaves: no root */
        double a = m->s[j], b = m->s[j + 1], va = m->phi[j], vb = m->phi[j + 1];
        /* Only one end leaves: the piece ends where leaving stops. */
        if (!m->ok[j]) {
            a = m->edge_s[j];
            va = m->edge_phi[j];
        } else if (!m->ok[j + 1]) {
            b = m->edge_s[j];
            vb = m->edge_phi[j];
        }
        while (c < m->n_caustics && m->caustic[c].s < a) ++c;
        /* A caustic inside splits the interval into two monotone pieces. */
        for (; c < m->n_caustics && m->caustic[c].s <= b; ++c) {
            double sc = m->caustic[c].s, vc = va + wrap_angle(m->caustic[c].phi - va);
            n = piece_roots(m, a, sc, va, vc, phi, paths, s_roots, n);
            a = sc;
            va = vc;
        }
        n = piece_roots(m, a, b, va, vb, phi, paths, s_roots, n);
    }
    return n;
}
