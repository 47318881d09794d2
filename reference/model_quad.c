/* The quad-precision reference model (model_quad.h). */
#include <quadmath.h>

#include <string.h>

#include "ellipse_quad.h"
#include "model_internal.h"
#include "model_quad.h"
#include "power.h"

typedef __float128 q;

/* The cubic ellipse's TRT power scale, the traced ellipse's bare TRT power over the
 * power the cubic's own lobe carries (power.h's table of a library model of the same
 * fiber), kept for the last fiber. */
static void trt_power_scale(const marschner_params_t *P, double sin_n, double cos_n, double phi,
                            double scale[3])
{
    static marschner_model_t *model;
    static marschner_params_t key;
    if (!model || memcmp(&key, P, sizeof key) != 0) {
        marschner_model_destroy(model);
        model = NULL;
        marschner_params_t p = *P;
        p.azimuthal = MARSCHNER_AZIMUTHAL_CUBIC;
        if (marschner_model_create(&p, &model) != MARSCHNER_SUCCESS) {
            scale[0] = scale[1] = scale[2] = NAN;
            return;
        }
        key = *P;
    }
    ellipse_trt_scale(&model->residual_ellipse, sin_n, cos_n, phi, scale, NULL);
}

#define QPI M_PIq

static q wrapq(q x)
{
    while (x > QPI) x -= 2 * QPI;
    while (x <= -QPI) x += 2 * QPI;
    return x;
}

static q gauss(q sd, q x) { return expq(-x * x / (2 * sd * sd)) / (sd * sqrtq(2 * QPI)); }

/* log I0(x), x >= 0: the power series below 100, the asymptotic series
 * x - log(2 pi x) / 2 + log sum ((2k-1)!!)^2 / (k! (8x)^k) above (its smallest term
 * there is near e^{-200}). */
static q log_i0(q x)
{
    q term = 1, sum = 1;
    if (x < 100) {
        for (int k = 1; term > 1e-40Q * sum; ++k) {
            term *= x * x / (4 * (q)k * k);
            sum += term;
        }
        return logq(sum);
    }
    for (int k = 1; k < 200 && term > 1e-40Q * sum; ++k) {
        term *= (2 * k - 1) * (2 * k - 1) / (8 * x * k);
        sum += term;
    }
    return x - logq(2 * QPI * x) / 2 + logq(sum);
}

/* d'Eon et al. 2011's M_p as pbrt-v3 writes it, csch(1/v) / (2v)
 * exp(-sin ti' sin tr / v) I0(cos ti' cos tr / v), v = (2 beta)^2, ti' = ti - 2 alpha,
 * taken in logarithms (log csch y = log 2 - y - log(1 - e^{-2y})). */
static q deon(q alpha, q beta, q ti, q tr)
{
    q v = 4 * beta * beta, tp = ti - 2 * alpha;
    q a = fabsq(cosq(tp) * cosq(tr)) / v, b = sinq(tp) * sinq(tr) / v;
    q log_csch = logq(2) - 1 / v - log1pq(-expq(-2 / v));
    return expq(log_i0(a) - b + log_csch - logq(2 * v));
}

/* Unpolarised 3D Fresnel reflectance into index eta at incidence cos chi. */
static q fresnel3d(q eta, q cos_chi)
{
    q sin_chi = sqrtq(fmaxq(1 - cos_chi * cos_chi, 0));
    q sin_t = sin_chi / eta, cos_t = sqrtq(1 - sin_t * sin_t);
    q rs = (cos_chi - eta * cos_t) / (cos_chi + eta * cos_t);
    q rp = (eta * cos_chi - cos_t) / (eta * cos_chi + cos_t);
    return (rs * rs + rp * rp) / 2;
}

/* One lobe's fiber and geometry: eta and etap its exit-angle map's (the paper's eta*
 * for a cubic ellipse's TRT), eta_att and etap_att the fiber's own, which its
 * Fresnel factors and chords take. */
typedef struct lobe_geom {
    int p, exact;
    q eta, etap, theta_d, c, a1, a3;
    q eta_att, etap_att;
} lobe_geom;

static q odd(const lobe_geom *g, q gamma)
{
    if (g->exact) return 2 * g->p * asinq(sinq(gamma) / g->etap) - 2 * gamma;
    return g->a1 * gamma + g->a3 * gamma * gamma * gamma;
}

static q slope(const lobe_geom *g, q gamma)
{
    if (g->exact) {
        q s = sinq(gamma) / g->etap;
        return 2 * g->p * cosq(gamma) / (g->etap * sqrtq(1 - s * s)) - 2;
    }
    return g->a1 + 3 * g->a3 * gamma * gamma;
}

/* The caustic gamma_c >= 0 where the slope vanishes, or -1 where there is none. */
static q caustic(const lobe_geom *g)
{
    if (g->p != 2) return -1;
    if (g->exact) return g->etap <= 2 ? asinq(sqrtq((4 - g->etap * g->etap) / 3)) : -1;
    return g->a1 >= 0 ? sqrtq(-g->a1 / (3 * g->a3)) : -1;
}

/* Every root of odd(gamma) = phi - p pi (mod 2 pi) in [-pi/2, pi/2]. */
static int roots(const lobe_geom *g, q phi, q out[8])
{
    q gc = caustic(g);
    q ends[4];
    int n_ends = 0;
    ends[n_ends++] = -QPI / 2;
    if (gc > 0) ends[n_ends++] = -gc, ends[n_ends++] = gc;
    ends[n_ends++] = QPI / 2;
    int n = 0;
    for (int piece = 0; piece + 1 < n_ends; ++piece) {
        q lo = ends[piece], hi = ends[piece + 1];
        q olo = odd(g, lo), ohi = odd(g, hi);
        for (int k = -2; k <= 2; ++k) {
            q t = wrapq(phi - g->p * QPI) + 2 * QPI * k;
            if (t < fminq(olo, ohi) || t > fmaxq(olo, ohi)) continue;
            q a = lo, b = hi, fa = olo - t, x = (lo + hi) / 2;
            for (int it = 0; it < 400; ++it) {
                q f = odd(g, x) - t;
                if (f == 0) break;
                if ((f < 0) == (fa < 0)) a = x, fa = f; else b = x;
                q d = slope(g, x), nx = d != 0 ? x - f / d : (a + b) / 2;
                if (!(nx > a && nx < b)) nx = (a + b) / 2;
                if (fabsq(nx - x) < 1e-33Q || b - a < 1e-33Q) { x = nx; break; }
                x = nx;
            }
            if (n < 8) out[n++] = x;
        }
    }
    return n;
}

/* A(p, h) per channel: 3D Fresnel at cos chi = cos theta_d cos gamma; p chords of
 * 2 cos gamma_t / cos theta_t. */
static void attenuation(const lobe_geom *g, const double sigma[3], q gamma, q out[3])
{
    q f = fresnel3d(g->eta_att, cosq(g->theta_d) * cosq(gamma));
    if (g->p == 0) {
        out[0] = out[1] = out[2] = f;
        return;
    }
    q gt = asinq(sinq(gamma) / g->etap_att);
    q st = sinq(g->theta_d) / g->eta_att, ct = sqrtq(1 - st * st);
    q surface = (1 - f) * (1 - f) * powq(f, g->p - 1);
    for (int c = 0; c < 3; ++c)
        out[c] = surface * expq(-(q)sigma[c] * g->p * 2 * cosq(gt) / ct);
}

static void azimuthal(const marschner_params_t *P, const lobe_geom *g, q phi, q out[3])
{
    out[0] = out[1] = out[2] = 0;
    if (g->p == 0) { /* gamma = -phi/2, |dphi/dh| = 2 / cos gamma */
        q a[3];
        attenuation(g, P->sigma_a, -phi / 2, a);
        for (int c = 0; c < 3; ++c) out[c] = a[c] * cosq(phi / 2) / 4;
        return;
    }
    q r[8];
    int n = roots(g, phi, r);
    q gc = caustic(g), phic = 0, t = 1, w = P->glint_width;
    /* GLINTS off: the bare TRT lobe, no suppression and no glint (params.h). */
    int glints = (P->features & MARSCHNER_FEATURE_GLINTS) != 0;
    if (g->p == 2 && !glints) t = 0;
    if (g->p == 2 && glints) {
        if (gc >= 0) phic = wrapq(odd(g, gc));
        else {
            q s = fminq(fmaxq((g->etap - 2) / (q)P->glint_fade, 0), 1);
            t = 1 - s * s * (3 - 2 * s);
        }
    }
    for (int k = 0; k < n; ++k) {
        q d = fabsq(slope(g, r[k]));
        q weight;
        if (g->p == 2) {
            q dp = wrapq(phi - phic), dm = wrapq(phi + phic);
            q sp = 1 - t * expq(-dp * dp / (2 * w * w)), sm = 1 - t * expq(-dm * dm / (2 * w * w));
            weight = d > 0 ? cosq(r[k]) * sp * sm / (2 * d) : 0; /* the limit at a caustic */
        } else {
            weight = cosq(r[k]) / (2 * d);
        }
        q a[3];
        attenuation(g, P->sigma_a, r[k], a);
        for (int c = 0; c < 3; ++c) out[c] += weight * a[c];
    }
    if (g->p == 2 && glints && t > 0 && P->glint_scale > 0) {
        q g0 = gc >= 0 ? gc : 0;
        q hc = sinq(g0);
        /* d2phi/dh2 at h_c by the chain rule, slope = 0 there. */
        q curv;
        if (g->exact) {
            q x = 1 / g->etap, u = 1 - x * x * hc * hc, v = 1 - hc * hc;
            curv = fabsq(4 * x * x * x * hc / (u * sqrtq(u)) - 2 * hc / (v * sqrtq(v)));
        } else {
            curv = fabsq(6 * g->a3 * g0) / (cosq(g0) * cosq(g0));
        }
        q dh = P->glint_limit;
        if (curv > 0) dh = fminq(dh, 2 * sqrtq(2 * w / curv));
        q dp = wrapq(phi - phic), dm = wrapq(phi + phic);
        q a[3];
        attenuation(g, P->sigma_a, g0, a);
        for (int c = 0; c < 3; ++c)
            out[c] += t * P->glint_scale * a[c] * dh * (gauss(w, dp) + gauss(w, dm));
    }
}

void quad_eval(const marschner_params_t *P, int exact, q theta_i, q phi_i, q theta_r, q phi_r,
               q lobes[9])
{
    if (P->longitudinal == MARSCHNER_LONGITUDINAL_DEON) {
        /* d'Eon's configuration is normalised at the eye: the light-normalised form
         * below with the directions exchanged (docs/model.md, "Energy"). */
        q t = theta_i;
        theta_i = theta_r;
        theta_r = t;
        t = phi_i;
        phi_i = phi_r;
        phi_r = t;
    }
    q th = (theta_i + theta_r) / 2, td = (theta_r - theta_i) / 2;
    q phi = wrapq(fmodq(phi_r - phi_i, 2 * QPI));
    q a = P->eccentricity, eta = P->eta;
    q e1 = 2 * (eta - 1) * a * a - eta + 2, e2 = 2 * (eta - 1) / (a * a) - eta + 2;
    /* The paper's formula with its angle from the minor axis: phi_h - pi/2 from v,
     * the major axis (docs/model.md), so cos(2 phi_h) enters with its sign turned. */
    int eta_star_trt = a < 1 && !exact && (P->features & MARSCHNER_FEATURE_ECCENTRICITY);
    q eta_star = eta_star_trt ? (e1 + e2) / 2 - cosq(phi_i + phi_r) * (e1 - e2) / 2 : eta;
    for (int p = 0; p < 3; ++p) {
        lobe_geom g;
        g.p = p;
        g.exact = exact;
        g.eta = p == 2 ? eta_star : eta;
        /* N_p refracts at theta_d, or at the fixed end with d'Eon's lobe (params.h). */
        q tn = P->longitudinal == MARSCHNER_LONGITUDINAL_DEON ? theta_i : td;
        g.theta_d = tn;
        g.etap = sqrtq(g.eta * g.eta - sinq(tn) * sinq(tn)) / cosq(tn);
        g.eta_att = eta;
        g.etap_att = sqrtq(eta * eta - sinq(tn) * sinq(tn)) / cosq(tn);
        g.c = asinq(1 / g.etap);
        g.a1 = 6 * p * g.c / QPI - 2;
        g.a3 = -8 * p * g.c / (QPI * QPI * QPI);
        q n[3];
        /* Exact mode traces an elliptical cross section (docs/model.md). */
        if (exact && a < 1 && (P->features & MARSCHNER_FEATURE_ECCENTRICITY))
            quad_ellipse_azimuthal(P, p, tn, phi_i, phi, n);
        else
            azimuthal(P, &g, phi, n);
        if (p == 2 && eta_star_trt) {
            /* Its power the traced ellipse's: the library's own tabulated ratio
             * (power.h), the one factor this reference takes from the library. */
            double scale[3];
            trt_power_scale(P, (double)fabsq(sinq(tn)), (double)cosq(tn), (double)phi_i, scale);
            for (int c = 0; c < 3; ++c) n[c] *= scale[c];
        }
        /* The factor of N_p: the Gaussian's M_p / cos^2 theta_d, d'Eon's 2 M_p / cos theta_r. */
        q m = P->longitudinal == MARSCHNER_LONGITUDINAL_DEON
                  ? 2 * deon(P->alpha[p], P->beta[p], theta_i, theta_r) / cosq(theta_r)
                  : gauss(P->beta[p], th - P->alpha[p]) / (cosq(td) * cosq(td));
        for (int c = 0; c < 3; ++c) lobes[3 * p + c] = m * n[c];
    }
}

static q total0(const marschner_params_t *P, int exact, q ti, q pi_, q tr, q pr)
{
    q l[9];
    quad_eval(P, exact, ti, pi_, tr, pr, l);
    return l[0] + l[3] + l[6];
}

double quad_condition(const marschner_params_t *P, int exact, double theta_i, double phi_i,
                      double theta_r, double phi_r)
{
    q ti = theta_i, pi_ = phi_i, tr = theta_r, pr = phi_r, h = 1e-15Q;
    q s = total0(P, exact, ti, pi_, tr, pr);
    if (!(s > 0)) return 1;
    /* theta_h moves both thetas alike, theta_d apart; stay inside [-pi/2, pi/2]. */
    q lim = QPI / 2;
    q hh = fminq(h, fminq(lim - fmaxq(fabsq(ti), fabsq(tr)), h));
    q dth = 0, dtd = 0;
    if (hh > 0) {
        dth = (total0(P, exact, ti + hh, pi_, tr + hh, pr) - total0(P, exact, ti - hh, pi_, tr - hh, pr)) / (2 * hh);
        dtd = (total0(P, exact, ti - hh, pi_, tr + hh, pr) - total0(P, exact, ti + hh, pi_, tr - hh, pr)) / (2 * hh);
    }
    q dphi = (total0(P, exact, ti, pi_, tr, pr + h) - total0(P, exact, ti, pi_, tr, pr - h)) / (2 * h);
    q scale = (fabsq(ti) + fabsq(tr)) / 2;
    q k = (fabsq(dth) + fabsq(dtd)) * scale / s + fabsq(dphi) * QPI / s + 1;
    return (double)k;
}
