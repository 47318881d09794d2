/* Continuity and sanity where the model's pieces meet:
 * - no jump beyond what the local slope allows across eta' = 2 (where the TRT
 *   glint branch changes and t must fall continuously: the original notes'
 *   t = smoothstep would drop the glint there at once), across branch edges of
 *   phi + 2 pi k, as |h| -> 1 at the ends of the TT and TRT ranges, at phi = 0
 *   and across phi = +-pi;
 * - no caustic spike survives the glint replacement, probed down to 1e-15 from
 *   the cubic's caustic phi_c (computed here in long double from c = asin(1/eta'));
 * - finite, non-negative S on a dense grid including theta = +-90 deg. */
#include <marschner/marschner.h>

#include "check.h"
#include "reference.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static int32_t azimuthal_mode; /* the checks run with the cubic and exact Snell */

static marschner_model_t *model_with(double eta, double glint_scale)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.azimuthal = azimuthal_mode;
    p.eta = eta;
    p.glint_scale = glint_scale;
    marschner_model_t *m = NULL;
    CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "create");
    return m;
}

/* One lobe (or the total, lobe < 0), channel 0, at theta_d with theta_h = 0. */
static double lobe_at(const marschner_model_t *m, int lobe, double theta_d, double phi)
{
    double rgb[3], lobes[9];
    marschner_eval_angles(m, -theta_d, 0.0, theta_d, phi, rgb, lobes);
    return lobe < 0 ? rgb[0] : lobes[3 * lobe];
}

typedef double (*curve)(const void *ctx, double x);

/* The jump over [x0 - d, x0 + d] may be at most 3 times the larger neighbouring
 * change over the same width (a kink or a sqrt edge passes, a step does not). */
static void check_continuous(const char *what, curve f, const void *ctx, double x0, double d)
{
    double jump = fabs(f(ctx, x0 + d) - f(ctx, x0 - d));
    double right = fabs(f(ctx, x0 + 3 * d) - f(ctx, x0 + d));
    double left = fabs(f(ctx, x0 - d) - f(ctx, x0 - 3 * d));
    double scale = fmax(fabs(f(ctx, x0 + d)), fabs(f(ctx, x0 - d)));
    CHECK(jump <= 3 * fmax(left, right) + 1e-13 * scale,
          "%s: jump %.3g at %.17g, neighbours %.3g %.3g (value %.3g)", what, jump, x0, left,
          right, scale);
}

typedef struct along_theta_d {
    const marschner_model_t *m;
    int lobe;
    double phi;
} along_theta_d;

static double f_theta_d(const void *ctx, double x)
{
    const along_theta_d *c = ctx;
    return lobe_at(c->m, c->lobe, x, c->phi);
}

typedef struct along_phi {
    const marschner_model_t *m;
    int lobe;
    double theta_d;
} along_phi;

static double f_phi(const void *ctx, double x)
{
    const along_phi *c = ctx;
    return lobe_at(c->m, c->lobe, c->theta_d, x);
}

static void check_eta_prime_two(void)
{
    const double eta = 1.55;
    marschner_model_t *m = model_with(eta, 0.5), *dark = model_with(eta, 0.0);
    /* eta' = 2 where 3 sin^2 theta_d = 4 - eta^2. */
    double td2 = asin(sqrt((4 - eta * eta) / 3));
    const double phis[] = {0.0, 0.05, 0.2, 0.5, -0.3, 1.0};
    for (int k = 0; k < 6; ++k) {
        along_theta_d c = {m, MARSCHNER_LOBE_TRT, phis[k]};
        for (double d = 1e-4; d >= 1e-8; d /= 100) check_continuous("TRT across eta' = 2", f_theta_d, &c, td2, d);
    }
    /* The glint carries a large share of TRT at eta' = 2: dropping it there, as
     * t = smoothstep would, is a jump far above the bound checked above. */
    double with = lobe_at(m, MARSCHNER_LOBE_TRT, td2, 0.0);
    double without = lobe_at(dark, MARSCHNER_LOBE_TRT, td2, 0.0);
    printf("TRT at eta' = 2, phi = 0: %.6g with glints, %.6g without\n", with, without);
    CHECK(with - without > 0.2 * with, "the glint is only %.3g of %.3g at eta' = 2",
          with - without, with);
    marschner_model_destroy(m);
    marschner_model_destroy(dark);
}

static void check_phi_edges(void)
{
    const double eta = 1.55;
    marschner_model_t *m = model_with(eta, 0.5);
    const double tds[] = {0.0, 10 * DEG, 30 * DEG, 46 * DEG, 60 * DEG, 80 * DEG};
    for (int k = 0; k < 6; ++k) {
        double td = tds[k];
        double ep = (double)ref_eta_prime(eta, td), c = asin(1 / ep);
        /* TT spans |phi| >= 2c: its ends are the |h| -> 1 paths. */
        along_phi tt = {m, MARSCHNER_LOBE_TT, td};
        check_continuous("TT range end", f_phi, &tt, 2 * c, 1e-7);
        check_continuous("TT range end", f_phi, &tt, -2 * c, 1e-7);
        /* TRT's end value |O(pi/2)| = |4c - pi|, where a branch appears. */
        along_phi trt = {m, MARSCHNER_LOBE_TRT, td};
        check_continuous("TRT range end", f_phi, &trt, fabs(4 * c - PI), 1e-7);
        check_continuous("TRT range end", f_phi, &trt, -fabs(4 * c - PI), 1e-7);
        /* phi = 0 and across phi = +-pi (S at pi + x is S at -pi + x). */
        for (int lobe = -1; lobe < 3; ++lobe) {
            along_phi all = {m, lobe, td};
            check_continuous("phi = 0", f_phi, &all, 0.0, 1e-7);
            check_continuous("phi = pi", f_phi, &all, PI, 1e-7);
        }
    }
    marschner_model_destroy(m);
}

static void check_no_spike(void)
{
    const double eta = 1.55;
    marschner_model_t *m = model_with(eta, 0.5);
    const double tds[] = {0.0, 20 * DEG, 40 * DEG, 46 * DEG};
    for (int k = 0; k < 4; ++k) {
        double td_in = 0.5 * (tds[k] - (-tds[k]));
        long double ep = ref_eta_prime(eta, td_in), c = asinl(1.0L / ep), phic;
        if (azimuthal_mode == MARSCHNER_AZIMUTHAL_CUBIC) {
            long double gc = REF_PI / 2 * sqrtl(1 - REF_PI / (6 * c));
            phic = (12 * c / REF_PI - 2) * gc - 16 * c / (REF_PI * REF_PI * REF_PI) * gc * gc * gc;
        } else { /* exact Snell: h_c = sqrt((4 - eta'^2) / 3) */
            long double hc = sqrtl((4 - ep * ep) / 3);
            phic = 4 * asinl(hc / ep) - 2 * asinl(hc);
        }
        /* The smooth envelope: the largest value on a coarse grid around phi_c. */
        double envelope = 0;
        for (int j = -30; j <= 30; ++j)
            envelope = fmax(envelope, lobe_at(m, MARSCHNER_LOBE_TRT, tds[k], (double)phic + 0.01 * j));
        double peak = 0;
        for (int e = 1; e <= 15; ++e)
            for (int s = -1; s <= 1; s += 2) {
                double v = lobe_at(m, MARSCHNER_LOBE_TRT, tds[k], (double)phic + s * pow(10.0, -e));
                CHECK(isfinite(v) && v >= 0, "TRT %g near the caustic", v);
                peak = fmax(peak, v);
            }
        double at = lobe_at(m, MARSCHNER_LOBE_TRT, tds[k], (double)phic);
        CHECK(isfinite(at) && at >= 0, "TRT at the caustic: %g", at);
        printf("%s theta_d %4.1f deg: eta' %.4Lf, phi_c %.5Lf rad; TRT near phi_c at most %.5g, envelope %.5g\n",
               azimuthal_mode ? "exact" : "cubic", tds[k] / DEG, ep, phic, fmax(peak, at), envelope);
        CHECK(fmax(peak, at) <= 1.05 * envelope, "a spike survives at theta_d %g: %g vs %g",
              tds[k] / DEG, fmax(peak, at), envelope);
    }
    marschner_model_destroy(m);
}

static void check_dense_grid(void)
{
    /* Near the lower limit of eta of each mode, typical, past eta' = 2, large. */
    const double etas[] = {azimuthal_mode ? 1.01 : 1.16, 1.55, 2.5, 10.0};
    for (int e = 0; e < 4; ++e) {
        marschner_model_t *m = model_with(etas[e], 2.0);
        int n = 0;
        for (int i = 0; i <= 36; ++i)
            for (int r = 0; r <= 36; ++r)
                for (int j = 0; j <= 72; ++j) {
                    double ti = (i - 18) * 5 * DEG, tr = (r - 18) * 5 * DEG;
                    if (i == 0) ti = -PI / 2; /* the double nearest -90 deg exactly */
                    if (r == 36) tr = PI / 2;
                    double rgb[3], lobes[9];
                    marschner_eval_angles(m, ti, 0.0, tr, (j - 36) * 5 * DEG, rgb, lobes);
                    int ok = 1;
                    for (int k = 0; k < 9; ++k) ok &= isfinite(lobes[k]) && lobes[k] >= 0;
                    CHECK(ok, "eta %g: S not finite or negative at %d %d %d", etas[e], i, r, j);
                    ++n;
                }
        marschner_model_destroy(m);
    }
}

int main(void)
{
    for (int mode = 0; mode < 2; ++mode) {
        azimuthal_mode = mode ? MARSCHNER_AZIMUTHAL_EXACT : MARSCHNER_AZIMUTHAL_CUBIC;
        check_eta_prime_two();
        check_phi_edges();
        check_no_spike();
        check_dense_grid();
    }
    return check_finish("test_continuity");
}
