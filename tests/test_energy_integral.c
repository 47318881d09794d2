/* The integral of N_p over phi equals the h-average of A(p, h):
 *   int_{-pi}^{pi} N_p(phi) dphi = 1/2 int_{-1}^{1} A(p, h) dh,
 * since N_p sums A / |2 dphi/dh| over every path h exiting at phi. The left side
 * integrates the library's N_p (from S_p through the public API) by Simpson's
 * rule; the right side integrates reference.h's independent A(p, h) in gamma_i.
 * The same right side with each of the original notes' slips alone (1 - F for the
 * internal reflection, T once instead of T^p, the chord 2 cos 2 gamma_i), with all
 * three, and with the paper's absorption 2(1 + cos 2 gamma_t), is shown to differ by
 * far more than the tolerance, so the test tells the corrected forms from each. */
#include <marschner/marschner.h>

#include "check.h"
#include "reference.h"

typedef enum {
    A_CORRECTED,
    A_NOTES_ONE_MINUS_F, /* (1 - F)^(p-1) for the internal reflections, alone */
    A_NOTES_T_ONCE,      /* T instead of T^p, alone */
    A_NOTES_CHORD,       /* the chord 2 cos 2 gamma_i, alone */
    A_SEED_NOTES,        /* all three */
    A_PAPER_CHORD,       /* the paper's 2 (1 + cos 2 gamma_t) */
    A_VARIANTS
} a_variant;

static const char *variant_names[A_VARIANTS] = {
    "corrected", "notes' (1-F)^(p-1)", "notes' T once", "notes' chord", "notes' A", "paper's chord"};

/* The attenuation in one of its three published forms, one channel. */
static long double attenuation(a_variant v, int p, long double eta, long double td,
                               long double sigma, long double h)
{
    if (p == 0) return ref_fresnel(eta, ref_incidence(td, asinl(h)));
    if (v == A_CORRECTED) return ref_attenuation(p, eta, td, sigma, h);
    long double ep = ref_eta_prime(eta, td), gi = asinl(h), gt = asinl(h / ep);
    long double f = ref_fresnel(eta, ref_incidence(td, gi));
    long double st = sinl(td) / eta, ctt = sqrtl(1 - st * st);
    long double internal = v == A_NOTES_ONE_MINUS_F || v == A_SEED_NOTES ? 1 - f : f;
    long double chord = 2.0L * cosl(gt) / ctt; /* the corrected chord, in 3D */
    if (v == A_NOTES_CHORD) chord = 2.0L * cosl(2.0L * gi) / ctt;
    if (v == A_SEED_NOTES) chord = 2.0L * cosl(2.0L * gi); /* as the notes print it */
    if (v == A_PAPER_CHORD) chord = 2.0L * (1.0L + cosl(2.0L * gt)) / ctt;
    int chords = v == A_NOTES_T_ONCE || v == A_SEED_NOTES ? 1 : p;
    return (1 - f) * (1 - f) * powl(internal, p - 1) * expl(-sigma * chord * chords);
}

/* 1/2 int A dh = 1/2 int A(sin g) cos g dg over [-pi/2, pi/2], Simpson. */
static long double h_average(a_variant v, int p, long double eta, long double td,
                             long double sigma)
{
    const int n = 20000;
    long double step = REF_PI / n, sum = 0;
    for (int k = 0; k <= n; ++k) {
        long double g = -REF_PI / 2 + k * step;
        long double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
        sum += w * attenuation(v, p, eta, td, sigma, sinl(g)) * cosl(g);
    }
    return 0.5L * sum * step / 3.0L;
}

/* int N_p dphi from the library, channel 0, Simpson over (-pi, pi]. */
static double phi_integral(const marschner_model_t *m, const marschner_params_t *p, int lobe,
                           double td)
{
    const int n = 200000;
    double th = p->alpha[lobe]; /* M_p at its peak, known exactly */
    double theta_i = th - td, theta_r = th + td;
    double td_in = 0.5 * (theta_r - theta_i), th_in = 0.5 * (theta_r + theta_i);
    double mp = (double)ref_gaussian(p->beta[lobe], th_in - p->alpha[lobe]);
    double cd2 = cos(td_in) * cos(td_in);
    double step = 2 * 3.14159265358979323846 / n, sum = 0;
    for (int k = 0; k <= n; ++k) {
        double phi = -3.14159265358979323846 + k * step, rgb[3], lobes[9];
        marschner_eval_angles(m, theta_i, 0.0, theta_r, phi, rgb, lobes);
        double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
        sum += w * lobes[3 * lobe] * cd2 / mp;
    }
    return sum * step / 3.0;
}

static int32_t azimuthal_mode; /* each check runs with the cubic and exact Snell */

static void check_lobe_tol(double eta, double sigma, int lobe, double td_deg, uint32_t features,
                           double tol)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.features = features;
    p.azimuthal = azimuthal_mode;
    p.eta = eta;
    p.sigma_a[0] = sigma;
    marschner_model_t *m = NULL;
    CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "create eta %g", eta);
    double td = td_deg * 3.14159265358979323846 / 180.0;
    double got = phi_integral(m, &p, lobe, td);
    double td_in = 0.5 * ((p.alpha[lobe] + td) - (p.alpha[lobe] - td));
    long double want = h_average(A_CORRECTED, lobe, eta, td_in, sigma);
    double err = fabs(got - (double)want) / (double)want;
    CHECK(err < tol, "lobe %d eta %g sigma %g theta_d %g: int N = %.12g, h-average A = %.12Lg (rel %.2g)",
          lobe, eta, sigma, td_deg, got, want, err);
    printf("%s lobe %d eta %.2f sigma_a %.2f theta_d %4.1f%s: int N dphi %.10f  avg A %.10Lf  rel %.1e",
           azimuthal_mode ? "exact" : "cubic", lobe, eta, sigma, td_deg,
           features & MARSCHNER_FEATURE_GLINTS ? "" : " glints off", got, want, err);
    for (int v = A_NOTES_ONE_MINUS_F; v < A_VARIANTS; ++v) {
        /* 1 - F and F differ only with an internal reflection (TRT); the absorption
         * slips only with absorption. */
        if (lobe == 0 || (v == A_NOTES_ONE_MINUS_F && lobe < 2)) continue;
        if (sigma == 0 && (v == A_NOTES_T_ONCE || v == A_NOTES_CHORD || v == A_PAPER_CHORD)) continue;
        if (v == A_NOTES_T_ONCE && lobe < 2) continue; /* T^1 = T for TT */
        if (v == A_SEED_NOTES && lobe < 2 && sigma == 0) continue; /* no slip shows */
        long double other = h_average((a_variant)v, lobe, eta, td_in, sigma);
        double d = fabs(got - (double)other) / (double)want;
        printf("  | %s off by %.1e", variant_names[v], d);
        CHECK(d > 0.1, "%s is indistinguishable here (%.2g)", variant_names[v], d); /* seen >= 0.66 */
    }
    printf("\n");
    marschner_model_destroy(m);
}

static void check_lobe(double eta, double sigma, int lobe, double td_deg)
{
    check_lobe_tol(eta, sigma, lobe, td_deg, MARSCHNER_FEATURE_ALL, 1e-10); /* seen: <= 3e-14 */
}

int main(void)
{
    const double td[] = {0, 20, 45, 70};
    for (int k = 0; k < 8; ++k) {
        azimuthal_mode = k < 4 ? MARSCHNER_AZIMUTHAL_CUBIC : MARSCHNER_AZIMUTHAL_EXACT;
        check_lobe(1.55, 0.0, MARSCHNER_LOBE_R, td[k % 4]);
        check_lobe(1.55, 0.0, MARSCHNER_LOBE_TT, td[k % 4]);
        check_lobe(1.55, 0.5, MARSCHNER_LOBE_TT, td[k % 4]);
        /* eta' >= 2.5 > 2 + d_eta': no caustic, no glint, the bare N_TRT. */
        check_lobe(2.5, 0.3, MARSCHNER_LOBE_TRT, td[k % 4]);
        check_lobe(2.5, 0.0, MARSCHNER_LOBE_TRT, td[k % 4]);
        /* Only exact Snell accepts eta near 1, where TT focuses hard. */
        if (azimuthal_mode == MARSCHNER_AZIMUTHAL_EXACT) check_lobe(1.05, 0.2, MARSCHNER_LOBE_TT, td[k % 4]);
        /* Glints off: the bare TRT with its caustics (eta' < 2 up to theta_d 47 deg)
         * carries the whole p = 2 power (1.2's suppressed lobe kept 11% of it at
         * theta_d 0). Simpson meets the caustics' 1/sqrt peaks and converges only
         * as sqrt(step): seen 4e-4 to 6.3e-3, worst at 45 deg, where they merge. */
        check_lobe_tol(1.55, 0.0, MARSCHNER_LOBE_TRT, td[k % 4],
                       MARSCHNER_FEATURE_ALL & ~(uint32_t)MARSCHNER_FEATURE_GLINTS, 1e-2);
        check_lobe_tol(1.55, 0.4, MARSCHNER_LOBE_TRT, td[k % 4],
                       MARSCHNER_FEATURE_ALL & ~(uint32_t)MARSCHNER_FEATURE_GLINTS, 1e-2);
    }
    return check_finish("test_energy_integral");
}
