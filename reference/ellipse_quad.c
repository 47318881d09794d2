/* N_p of an elliptical fiber in exact mode, in quad precision (ellipse_quad.h).
 *
 * Derived from docs/model.md ("Elliptical fibers") and Bravais' reduction: in the
 * normal plane the projected ray obeys Snell's law with eta' at every interface,
 * each interface reflects the 3D unpolarised Fresnel fraction at
 * cos chi = cos theta_d cos gamma (gamma its 2D angle outside the fiber), and a
 * chord is its 2D length over cos theta_t. The cross section has semi-axes
 * A = 1/sqrt(a) along v and B = sqrt(a) along w. A ray is traced by vectors and
 * ray-ellipse intersections; the offset across the light is u = h / R = sin s in
 * [-1, 1], R the shadow's half width, and per intercepted power
 * N_p = sum over paths of A(p) / (2 |dphi/du|) = A(p) cos s / (2 |dphi/ds|).
 * Roots: phi(s) on a grid, the cells where a path stops leaving (total internal
 * reflection at the exit) bisected to their edge, turning points (caustics)
 * bisected on the sign of the slope, and every root of phi(s) = phi + 2 pi k on
 * each monotone piece by the Illinois method inside its bracket; dphi/ds by
 * central differences (step 1e-12: truncation near 1e-24). */
#include <quadmath.h>

#include "ellipse_quad.h"

typedef __float128 q;

#define QPI M_PIq
#define GRID 64                 /* cells of the grid in s over [-pi/2, pi/2] */
#define STEP 1e-12Q             /* the central differences' step in s */
#define MAX_NODES (4 * GRID)
#define MAX_CAUSTICS 8

static q wrap(q x)
{
    while (x > QPI) x -= 2 * QPI;
    while (x <= -QPI) x += 2 * QPI;
    return x;
}

/* Unpolarised 3D Fresnel reflectance into index eta at incidence cos chi. */
static q fresnel(q eta, q cos_chi)
{
    q sin_chi = sqrtq(fmaxq(1 - cos_chi * cos_chi, 0));
    q sin_t = sin_chi / eta, cos_t = sqrtq(1 - sin_t * sin_t);
    q rs = (cos_chi - eta * cos_t) / (cos_chi + eta * cos_t);
    q rp = (eta * cos_chi - cos_t) / (eta * cos_chi + cos_t);
    return (rs * rs + rp * rp) / 2;
}

typedef struct fiber {
    int p;
    q A, B, R, eta, etap, cos_td, cos_tt, phi_i;
} fiber;

typedef struct path {
    int ok;      /* the path leaves after p chords */
    q phi;       /* exit azimuth minus phi_i, not wrapped */
    q surface;   /* the product of the interfaces' Fresnel factors */
    q length;    /* the 2D length inside */
} path;

/* The outward unit normal at (x, y) on the ellipse. */
static void normal(const fiber *f, const q x[2], q n[2])
{
    q nx = x[0] / (f->A * f->A), ny = x[1] / (f->B * f->B), l = sqrtq(nx * nx + ny * ny);
    n[0] = nx / l, n[1] = ny / l;
}

static void trace(const fiber *f, q s, path *out)
{
    q ci = cosq(f->phi_i), si = sinq(f->phi_i);
    q d[2] = {-ci, -si};            /* travelling towards the fiber */
    q h = f->R * sinq(s);
    q o[2] = {-si * h, ci * h}; /* the ray's point nearest the axis */
    /* |X + t D|^2 = 1 in coordinates scaled to the unit circle; the first root. Its
     * discriminant (X.D)^2 - D.D (X.X - 1) is R^2 - h^2 = R^2 cos^2 s by Lagrange's
     * identity (A B = 1, D.D = R^2), taken so to keep grazing rays exact. */
    q X[2] = {o[0] / f->A, o[1] / f->B}, D[2] = {d[0] / f->A, d[1] / f->B};
    q dd = D[0] * D[0] + D[1] * D[1], b = X[0] * D[0] + X[1] * D[1];
    q t = (-b - f->R * fabsq(cosq(s))) / dd;
    q x[2] = {o[0] + t * d[0], o[1] + t * d[1]}, n[2];
    normal(f, x, n);
    q cos_g = fminq(fmaxq(-(d[0] * n[0] + d[1] * n[1]), 0), 1);
    q F = fresnel(f->eta, f->cos_td * cos_g);
    out->ok = 1, out->length = 0;
    if (f->p == 0) {
        q e0 = d[0] + 2 * cos_g * n[0], e1 = d[1] + 2 * cos_g * n[1];
        out->phi = atan2q(e1, e0) - f->phi_i;
        out->surface = F;
        return;
    }
    out->surface = 1 - F;
    q r = 1 / f->etap, cos_t = sqrtq(1 - r * r * (1 - cos_g * cos_g));
    q v[2] = {r * d[0] + (r * cos_g - cos_t) * n[0], r * d[1] + (r * cos_g - cos_t) * n[1]};
    for (int k = 1; k <= f->p; ++k) {
        q Q[2] = {x[0] / f->A, x[1] / f->B}, V[2] = {v[0] / f->A, v[1] / f->B};
        q L = -2 * (Q[0] * V[0] + Q[1] * V[1]) / (V[0] * V[0] + V[1] * V[1]);
        x[0] += L * v[0], x[1] += L * v[1];
        out->length += L;
        normal(f, x, n);
        q cos_in = fminq(v[0] * n[0] + v[1] * n[1], 1);
        q sin_out = f->etap * sqrtq(fmaxq(1 - cos_in * cos_in, 0));
        int tir = sin_out >= 1;
        q cos_out = tir ? 0 : sqrtq(1 - sin_out * sin_out);
        q Fk = tir ? 1 : fresnel(f->eta, f->cos_td * cos_out); /* Stokes: the outside angle's */
        if (k < f->p) { /* an internal reflection */
            out->surface *= Fk;
            v[0] -= 2 * cos_in * n[0], v[1] -= 2 * cos_in * n[1];
            continue;
        }
        if (tir) {
            out->ok = 0;
            return;
        }
        out->surface *= 1 - Fk;
        q e0 = f->etap * v[0] + (cos_out - f->etap * cos_in) * n[0];
        q e1 = f->etap * v[1] + (cos_out - f->etap * cos_in) * n[1];
        out->phi = atan2q(e1, e0) - f->phi_i;
    }
}

/* phi at s, unwrapped to within pi of near. */
static q phi_near(const fiber *f, q s, q near, int *ok)
{
    path pa;
    trace(f, s, &pa);
    *ok = pa.ok;
    return near + wrap(pa.phi - near);
}

/* dphi/ds: central, or second-order one-sided where a neighbour does not leave. */
static q slope(const fiber *f, q s)
{
    int ok0, okp = 0, okm = 0;
    q p0 = phi_near(f, s, 0, &ok0), pp = 0, pm = 0;
    /* Past s = +-pi/2, u = sin s turns back: the stencil stays inside. */
    if (s + 2 * STEP <= QPI / 2) pp = phi_near(f, s + STEP, p0, &okp);
    if (s - 2 * STEP >= -QPI / 2) pm = phi_near(f, s - STEP, p0, &okm);
    if (okp && okm) return (pp - pm) / (2 * STEP);
    if (okm) {
        q pm2 = phi_near(f, s - 2 * STEP, p0, &okm);
        return (3 * p0 - 4 * pm + pm2) / (2 * STEP);
    }
    q pp2 = phi_near(f, s + 2 * STEP, p0, &okp);
    return (-3 * p0 + 4 * pp - pp2) / (2 * STEP);
}

typedef struct node {
    q s, phi;
    int ok;
} node;

static int by_s(const void *a, const void *b)
{
    q x = ((const node *)a)->s, y = ((const node *)b)->s;
    return (x > y) - (x < y);
}

/* The map's nodes: the grid, the edges where paths stop leaving, and the turning
 * points (returned also in caustic[], at most MAX_CAUSTICS). Sorted, unwrapped
 * along each run of leaving paths. */
static int build_map(const fiber *f, node *nodes, q *caustic, int *n_caustics)
{
    node grid[GRID + 1];
    int n = 0;
    *n_caustics = 0;
    for (int j = 0; j <= GRID; ++j) {
        q s = -QPI / 2 + QPI * j / GRID;
        path pa;
        trace(f, s, &pa);
        grid[j].s = s, grid[j].phi = pa.phi, grid[j].ok = pa.ok;
        nodes[n++] = grid[j];
    }
    for (int j = 0; j < GRID; ++j) { /* edges: bisect to the last leaving s */
        if (grid[j].ok == grid[j + 1].ok) continue;
        q in = grid[j].ok ? grid[j].s : grid[j + 1].s, out = grid[j].ok ? grid[j + 1].s : grid[j].s;
        for (int it = 0; it < 110 && fabsq(in - out) > 1e-32Q; ++it) {
            q mid = (in + out) / 2;
            path pa;
            trace(f, mid, &pa);
            if (pa.ok) in = mid; else out = mid;
        }
        path pa;
        trace(f, in, &pa);
        nodes[n].s = in, nodes[n].phi = pa.phi, nodes[n].ok = 1, ++n;
    }
    qsort(nodes, n, sizeof nodes[0], by_s);
    for (int j = 1; j < n; ++j)
        if (nodes[j].ok && nodes[j - 1].ok) nodes[j].phi = nodes[j - 1].phi + wrap(nodes[j].phi - nodes[j - 1].phi);
    /* Turning points: where the slope at consecutive nodes changes sign (R's map is
     * monotone), found by the Illinois method on the slope. */
    int base = n;
    q sl[MAX_NODES];
    for (int j = 0; j < base; ++j) sl[j] = f->p > 0 && nodes[j].ok ? slope(f, nodes[j].s) : 0;
    for (int j = 0; j + 1 < base; ++j) {
        if (f->p == 0 || !nodes[j].ok || !nodes[j + 1].ok) continue;
        if ((sl[j] > 0) == (sl[j + 1] > 0) || sl[j] == 0 || sl[j + 1] == 0) continue;
        q lo = nodes[j].s, hi = nodes[j + 1].s, flo = sl[j], fhi = sl[j + 1];
        int side = 0;
        for (int it = 0; it < 100 && hi - lo > 1e-30Q; ++it) {
            q mid = (lo * fhi - hi * flo) / (fhi - flo);
            if (!(mid > lo && mid < hi)) mid = (lo + hi) / 2;
            q fm = slope(f, mid);
            if (fm == 0) { lo = hi = mid; break; }
            if ((fm > 0) == (flo > 0)) {
                lo = mid, flo = fm;
                if (side == -1) fhi /= 2;
                side = -1;
            } else {
                hi = mid, fhi = fm;
                if (side == 1) flo /= 2;
                side = 1;
            }
            if (fabsq(fm) < 1e-20Q) { lo = hi = mid; break; }
        }
        q sc = (lo + hi) / 2;
        int ok;
        q pc = phi_near(f, sc, nodes[j].phi, &ok);
        if (!ok || n >= MAX_NODES) continue;
        nodes[n].s = sc, nodes[n].phi = pc, nodes[n].ok = 1, ++n;
        if (*n_caustics < MAX_CAUSTICS) caustic[(*n_caustics)++] = sc;
    }
    qsort(nodes, n, sizeof nodes[0], by_s);
    return n;
}

/* The least |dphi/du| = |dphi/ds| / cos s over the leaving paths: the grid's
 * least, then golden-section search on its two cells. */
static q flattest(const fiber *f, const node *nodes, int n, q *s_best)
{
    q best = -1;
    int at = -1;
    for (int j = 0; j < n; ++j) {
        if (!nodes[j].ok || fabsq(nodes[j].s) >= QPI / 2) continue;
        q m = fabsq(slope(f, nodes[j].s)) / cosq(nodes[j].s);
        if (best < 0 || m < best) best = m, at = j;
    }
    if (at < 0) return -1;
    q lo = at > 0 && nodes[at - 1].ok ? nodes[at - 1].s : nodes[at].s;
    q hi = at + 1 < n && nodes[at + 1].ok ? nodes[at + 1].s : nodes[at].s;
    q g = (sqrtq(5) - 1) / 2;
    for (int it = 0; it < 80 && hi - lo > 1e-30Q; ++it) {
        q a = hi - g * (hi - lo), b = lo + g * (hi - lo);
        q fa = fabsq(slope(f, a)) / cosq(a), fb = fabsq(slope(f, b)) / cosq(b);
        if (fa < fb) hi = b; else lo = a;
    }
    q s = (lo + hi) / 2, m = fabsq(slope(f, s)) / cosq(s);
    if (m < best) best = m, *s_best = s;
    else *s_best = nodes[at].s;
    return best;
}

static void attenuate(const fiber *f, const path *pa, const double sigma[3], q out[3])
{
    for (int c = 0; c < 3; ++c) out[c] = pa->surface * expq(-(q)sigma[c] * pa->length / f->cos_tt);
}

static q gauss(q sd, q x) { return expq(-x * x / (2 * sd * sd)) / (sd * sqrtq(2 * QPI)); }

void quad_ellipse_azimuthal(const marschner_params_t *P, int p, q theta_n, q phi_i, q phi, q out[3])
{
    fiber f;
    q a = P->eccentricity, st = sinq(theta_n);
    f.p = p;
    f.A = 1 / sqrtq(a), f.B = sqrtq(a);
    f.R = sqrtq(f.B * f.B * cosq(phi_i) * cosq(phi_i) + f.A * f.A * sinq(phi_i) * sinq(phi_i));
    f.eta = P->eta;
    f.etap = sqrtq(f.eta * f.eta - st * st) / cosq(theta_n);
    f.cos_td = cosq(theta_n);
    f.cos_tt = sqrtq(1 - st * st / (f.eta * f.eta));
    f.phi_i = phi_i;
    out[0] = out[1] = out[2] = 0;

    node nodes[MAX_NODES];
    q caustic[MAX_CAUSTICS];
    int n_caustics;
    int n = build_map(&f, nodes, caustic, &n_caustics);

    /* The glints (TRT, GLINTS on, k_G > 0): each caustic at full strength; with
     * none, two coincident lobes at the flattest point faded by the eta'_e with
     * |dphi/du| = 2 - 4/eta'_e (the circle's rule past eta' = 2). */
    int glints = p == 2 && (P->features & MARSCHNER_FEATURE_GLINTS) && P->glint_scale > 0;
    q w = P->glint_width, t = 0, gl_s[MAX_CAUSTICS], gl_phi[MAX_CAUSTICS], gl_curv[MAX_CAUSTICS];
    int n_gl = 0;
    if (glints) {
        if (n_caustics > 0) {
            t = 1;
            for (int k = 0; k < n_caustics; ++k) {
                int ok;
                q sc = caustic[k];
                gl_s[k] = sc;
                gl_phi[k] = wrap(phi_near(&f, sc, 0, &ok));
                /* d2phi/du2 at a turning point: phi_ss / cos^2 s, phi_ss by the
                 * second difference at step 1e-8 (rounding and truncation ~1e-17). */
                q hs = 1e-8Q, pc = phi_near(&f, sc, 0, &ok);
                q pss = (phi_near(&f, sc + hs, pc, &ok) - 2 * pc + phi_near(&f, sc - hs, pc, &ok)) / (hs * hs);
                gl_curv[k] = fabsq(pss) / (cosq(sc) * cosq(sc));
            }
            n_gl = n_caustics;
        } else {
            q sf = 0, m = flattest(&f, nodes, n, &sf);
            if (m >= 0 && m < 2) {
                q eta_e = 4 / (2 - m), x = fminq(fmaxq((eta_e - 2) / (q)P->glint_fade, 0), 1);
                t = 1 - x * x * (3 - 2 * x);
                int ok;
                for (int k = 0; k < 2; ++k) {
                    gl_s[k] = sf, gl_phi[k] = wrap(phi_near(&f, sf, 0, &ok)), gl_curv[k] = 0;
                }
                n_gl = t > 0 ? 2 : 0;
            }
        }
    }
    q supp = 1;
    for (int k = 0; k < n_gl; ++k) {
        q dp = wrap(phi - gl_phi[k]);
        supp *= 1 - t * expq(-dp * dp / (2 * w * w));
    }

    for (int j = 0; j + 1 < n; ++j) {
        const node *lo = &nodes[j], *hi = &nodes[j + 1];
        if (!lo->ok || !hi->ok || hi->s <= lo->s) continue;
        q pmin = fminq(lo->phi, hi->phi), pmax = fmaxq(lo->phi, hi->phi);
        for (int k = -4; k <= 4; ++k) {
            q target = wrap(phi) + 2 * QPI * k;
            if (target < pmin || target >= pmax) continue; /* half open: a root on a node once */
            q a_ = lo->s, b_ = hi->s, fa = lo->phi - target, fb = hi->phi - target, x = a_;
            int side = 0;
            for (int it = 0; it < 200; ++it) { /* Illinois */
                x = (a_ * fb - b_ * fa) / (fb - fa);
                if (!(x > a_ && x < b_)) x = (a_ + b_) / 2;
                int ok;
                q fx = phi_near(&f, x, (lo->phi + hi->phi) / 2, &ok) - target;
                if (fx == 0 || b_ - a_ < 1e-32Q) break;
                if ((fx > 0) == (fa > 0)) {
                    a_ = x, fa = fx;
                    if (side == -1) fb /= 2;
                    side = -1;
                } else {
                    b_ = x, fb = fx;
                    if (side == 1) fa /= 2;
                    side = 1;
                }
                if (fabsq(fx) < 1e-33Q) break;
            }
            path pa;
            trace(&f, x, &pa);
            if (!pa.ok) continue;
            q d = fabsq(slope(&f, x));
            if (!(d > 0)) continue;
            q att[3], weight = cosq(x) * supp / (2 * d);
            attenuate(&f, &pa, P->sigma_a, att);
            for (int c = 0; c < 3; ++c) out[c] += weight * att[c];
        }
    }
    /* Each glint: t k_G A(u_c) du g(w; phi - phi_c), du = min(dh_M, 2 sqrt(2 w / |d2phi/du2|)). */
    for (int k = 0; k < n_gl; ++k) {
        q du = P->glint_limit;
        if (gl_curv[k] > 0) du = fminq(du, 2 * sqrtq(2 * w / gl_curv[k]));
        path pa;
        trace(&f, gl_s[k], &pa);
        if (!pa.ok) continue;
        q att[3];
        attenuate(&f, &pa, P->sigma_a, att);
        q lobe = t * (q)P->glint_scale * du * gauss(w, wrap(phi - gl_phi[k]));
        for (int c = 0; c < 3; ++c) out[c] += lobe * att[c];
    }
}
