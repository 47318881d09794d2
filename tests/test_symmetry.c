/* Symmetries the model must have: reciprocity S(i, r) = S(r, i) for a circular
 * fiber (an elliptical one's R and TT in the cubic, which stay circular; its TRT takes
 * eta* and its power from the beam's side, per intercepted power as the exact
 * mode's, docs/model.md); N even in phi for a = 1; a circular fiber's S independent
 * of phi_h; a -> 1 joining the circular case; and an elliptical fiber's TRT that does
 * depend on phi_h. The exact ellipse is normalised per intercepted power, as the tracer:
 * there the reciprocal quantity is the cross-section W(phi_i) S(i, r), W the
 * shadow's width, checked on its bare lobes (the glint lobe is the paper's
 * construction around the caustics seen from the light, not reciprocal). */
#include <marschner/marschner.h>

#include "check.h"
#include "rng.h"

#define PI 3.14159265358979323846

static int32_t azimuthal_mode; /* the checks run with the cubic and exact Snell */

static marschner_model_t *make_with(double a, uint32_t features_off)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.azimuthal = azimuthal_mode;
    p.eccentricity = a;
    p.features &= ~features_off;
    marschner_model_t *m = NULL;
    CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "create a = %g", a);
    return m;
}

static marschner_model_t *make(double a) { return make_with(a, 0u); }

static void eval(const marschner_model_t *m, double ti, double pi_, double tr, double pr,
                 double lobes[9])
{
    double rgb[3];
    CHECK(marschner_eval_angles(m, ti, pi_, tr, pr, rgb, lobes) == MARSCHNER_SUCCESS, "eval");
}

/* Lobe values agree to tol relative to the largest lobe value of the item. */
static int lobes_close(const double *a, const double *b, double tol)
{
    double scale = 0;
    for (int k = 0; k < 9; ++k) scale = fmax(scale, fmax(fabs(a[k]), fabs(b[k])));
    for (int k = 0; k < 9; ++k)
        if (fabs(a[k] - b[k]) > tol * scale) return 0;
    return 1;
}

/* The width of the shadow of the ellipse of axis ratio a (semi-axes 1/sqrt(a)
 * along v, sqrt(a) along w) across light from azimuth phi. */
static double shadow_width(double a, double phi)
{
    double c = cos(phi), s = sin(phi);
    return 2.0 * sqrt(a * c * c + s * s / a);
}

/* The exact ellipse's bare lobes: W(phi_i) S(i, r) = W(phi_r) S(r, i). Up to
 * |theta| = 1.3 rad: nearer grazing (eta' > ~10) the paths that can leave lie in
 * windows narrower than the map's grid, which one direction may miss. */
static void check_ellipse_cross_section(void)
{
    marschner_model_t *bare = make_with(0.85, MARSCHNER_FEATURE_GLINTS);
    rng r = {77};
    for (int k = 0; k < 5000; ++k) {
        double ti = rng_range(&r, -1.3, 1.3), tr = rng_range(&r, -1.3, 1.3);
        double pi_ = rng_range(&r, -PI, PI), pr = rng_range(&r, -PI, PI);
        double a[9], b[9];
        eval(bare, ti, pi_, tr, pr, a);
        eval(bare, tr, pr, ti, pi_, b);
        double wi = shadow_width(0.85, pi_), wr = shadow_width(0.85, pr);
        for (int j = 0; j < 9; ++j) {
            a[j] *= wi;
            b[j] *= wr;
        }
        CHECK(lobes_close(a, b, 1e-8), "cross-section reciprocity (exact ellipse) at %g %g %g %g",
              ti, pi_, tr, pr);
    }
    marschner_model_destroy(bare);
}

static void check_mode(void)
{
    int exact = azimuthal_mode == MARSCHNER_AZIMUTHAL_EXACT;
    int r_differs = 0;
    marschner_model_t *round = make(1.0), *ellip = make(0.85), *near1 = make(1.0 - 1e-12);
    rng r = {2024};
    int differs_with_phi_h = 0;
    for (int k = 0; k < 20000; ++k) {
        double ti = rng_range(&r, -PI / 2, PI / 2), tr = rng_range(&r, -PI / 2, PI / 2);
        double pi_ = rng_range(&r, -PI, PI), pr = rng_range(&r, -PI, PI);
        double a[9], b[9];
        for (int e = 0; e < (exact ? 1 : 2); ++e) {
            const marschner_model_t *m = e ? ellip : round;
            eval(m, ti, pi_, tr, pr, a);
            eval(m, tr, pr, ti, pi_, b);
            if (e) a[6] = a[7] = a[8] = b[6] = b[7] = b[8] = 0.0; /* TRT: the beam's side */
            CHECK(lobes_close(a, b, 1e-12), "reciprocity (a = %s) at %g %g %g %g",
                  e ? "0.85, R and TT" : "1", ti, pi_, tr, pr);
        }
        /* Even in phi for a = 1. */
        double phi = pr - pi_;
        eval(round, ti, 0.0, tr, phi, a);
        eval(round, ti, 0.0, tr, -phi, b);
        CHECK(lobes_close(a, b, 1e-12), "N even in phi at %g %g %g", ti, tr, phi);
        /* a = 1: only phi_r - phi_i matters. */
        double shift = rng_range(&r, -10, 10);
        eval(round, ti, pi_ + shift, tr, pr + shift, b);
        eval(round, ti, pi_, tr, pr, a);
        CHECK(lobes_close(a, b, 1e-12), "phi_h dependence at a = 1 (%g %g %g %g)", ti, pi_, tr, pr);
        /* a -> 1 meets the circular path: a = 1 - 1e-12 moves eta* by ~2e-12, and
         * the far glint tails exp(-d^2 / 2 w_c^2) amplify that up to ~100-fold. */
        /* The exact ellipse traces its map and locates its caustics (and, merged,
         * its flattest point) numerically, to about 1e-8 in their glint lobes. */
        eval(near1, ti, pi_, tr, pr, b);
        CHECK(lobes_close(a, b, exact ? 1e-7 : 1e-8), "a = 1 - 1e-12 vs a = 1 at %g %g %g %g", ti,
              pi_, tr, pr);
        /* An elliptical fiber's TRT does change with phi_h. */
        eval(ellip, ti, pi_, tr, pr, a);
        eval(ellip, ti, pi_ + PI / 2, tr, pr + PI / 2, b);
        if (fabs(a[6] - b[6]) > 1e-3 * fmax(a[6], b[6])) ++differs_with_phi_h;
        double ra[9] = {a[0], a[1], a[2], a[3], a[4], a[5]}, rb[9] = {b[0], b[1], b[2], b[3], b[4], b[5]};
        if (!exact) {
            CHECK(lobes_close(ra, rb, 1e-12), "R and TT do not see eta*: %g %g, %g %g", a[0], b[0],
                  a[3], b[3]);
        } else if (fabs(a[0] - b[0]) > 1e-3 * fmax(a[0], b[0])) {
            ++r_differs; /* the traced ellipse: R too sees the curvature it meets */
        }
    }
    CHECK(differs_with_phi_h > 5000, "elliptical TRT changed with phi_h in only %d of 20000",
          differs_with_phi_h);
    if (exact) {
        CHECK(r_differs > 5000, "exact ellipse's R changed with phi_h in only %d of 20000", r_differs);
        check_ellipse_cross_section();
    }
    marschner_model_destroy(round);
    marschner_model_destroy(ellip);
    marschner_model_destroy(near1);
}

int main(void)
{
    azimuthal_mode = MARSCHNER_AZIMUTHAL_CUBIC;
    check_mode();
    azimuthal_mode = MARSCHNER_AZIMUTHAL_EXACT;
    check_mode();
    return check_finish("test_symmetry");
}
