/* The power integrals of power.c against an independent long-double reference:
 * the removed power (1/2) int A(2, h) (1 - S(phi(h))) dh of the glint suppression
 * and the residual (1/2) int A(2, h) F T / (1 - F T) dh, each by Simpson's rule on
 * 40000 intervals of gamma in [-pi/2, pi/2] (the integrands are smooth), from
 * reference.h's Fresnel and attenuation and the exit maps written from their
 * definitions. Prints the error of each Gauss-Legendre rule; the model's
 * (POWER_NODES, POWER_RESIDUAL_NODES) must be within 1e-6 relative everywhere here,
 * and the tables a model builds of them (power.h, what evaluations read since 1.4)
 * within 1e-9. */
#include "attenuation.h"
#include "exit_angle.h"
#include "numeric.h"
#include "power.h"

#include "check.h"
#include "reference.h"

#define DEG (3.14159265358979323846 / 180.0)

typedef struct setting {
    long double eta, td, sigma, w, fade;
    int exact;
} setting;

/* O(gamma) = phi(2, gamma) - 2 pi. */
static long double ref_odd(const setting *s, long double ep, long double g)
{
    if (s->exact) return 4.0L * asinl(sinl(g) / ep) - 2.0L * g;
    long double c = asinl(1.0L / ep);
    return (12.0L * c / REF_PI - 2.0L) * g - 16.0L * c / (REF_PI * REF_PI * REF_PI) * g * g * g;
}

static long double ref_wrap(long double x)
{
    while (x > REF_PI) x -= 2.0L * REF_PI;
    while (x <= -REF_PI) x += 2.0L * REF_PI;
    return x;
}

/* phi_c and the fade t of docs/model.md's glint pseudo-code. */
static void ref_caustic(const setting *s, long double ep, long double *phi_c, long double *t)
{
    *t = 1.0L;
    *phi_c = 0.0L;
    if (ep > 2.0L) {
        long double u = (ep - 2.0L) / s->fade;
        if (u > 1.0L) u = 1.0L;
        *t = 1.0L - u * u * (3.0L - 2.0L * u);
        return;
    }
    long double gc;
    if (s->exact) {
        gc = asinl(sqrtl((4.0L - ep * ep) / 3.0L));
    } else {
        long double c = asinl(1.0L / ep);
        gc = 0.5L * REF_PI * sqrtl(1.0L - REF_PI / (6.0L * c));
    }
    *phi_c = ref_wrap(ref_odd(s, ep, gc));
}

static long double ref_integrand(const setting *s, int residual, long double g)
{
    long double ep = ref_eta_prime(s->eta, s->td), h = sinl(g);
    long double a = ref_attenuation(2, s->eta, s->td, s->sigma, h);
    if (residual) {
        long double f = ref_fresnel(s->eta, ref_incidence(s->td, g));
        long double st = sinl(s->td) / s->eta, ctt = sqrtl(1.0L - st * st);
        long double tr = expl(-s->sigma * 2.0L * cosl(asinl(h / ep)) / ctt);
        return a * f * tr / (1.0L - f * tr) * cosl(g);
    }
    long double phi_c, t;
    ref_caustic(s, ep, &phi_c, &t);
    long double o = ref_odd(s, ep, g), iv = 1.0L / (2.0L * s->w * s->w);
    long double dp = ref_wrap(o - phi_c), dm = ref_wrap(o + phi_c);
    long double sp = 1.0L - t * expl(-dp * dp * iv), sm = 1.0L - t * expl(-dm * dm * iv);
    return a * (1.0L - sp * sm) * cosl(g);
}

static long double ref_power(const setting *s, int residual)
{
    const int n = 40000;
    long double step = REF_PI / n, sum = 0.0L;
    for (int k = 0; k <= n; ++k) {
        long double g = -REF_PI / 2 + k * step;
        long double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
        /* The ends: cos gamma = 0 and A = 0 there; skip the reference's grazing limits. */
        if (k == 0 || k == n) continue;
        sum += w * ref_integrand(s, residual, g);
    }
    return 0.5L * sum * step / 3.0L;
}

static double worst[2][5]; /* removed, residual */
static double worst_table[2];  /* the model's tables (power.h) */
static const int node_counts[5] = {6, 8, 12, 16, 24};

static void check_setting(const setting *s, int residual)
{
    double sigma[3] = {(double)s->sigma, (double)s->sigma, (double)s->sigma};
    double td = (double)s->td, eta = (double)s->eta;
    refraction r;
    refraction_init(&r, eta, eta - 1.0, fabs(sin(td)), cos(td));
    exit_map m;
    exit_map_init(&m, &r, 2, s->exact);
    glint_params g;
    glint_params_init(&g, 1, 0.5, (double)s->w, (double)s->fade, 0.5, 1);
    double t = 1.0;
    if (!m.caustic) {
        double u = clamp01((1.0 / m.x - 2.0) / g.fade);
        t = 1.0 - u * u * (3.0 - 2.0 * u);
    }
    long double want = ref_power(s, residual);
    printf("%s %s eta %.2Lf theta_d %4.1Lf sigma %.2Lf w_c %4.1Lf: %.12Lg", residual ? "residual" : "removed ",
           s->exact ? "exact" : "cubic", s->eta, s->td / DEG, s->sigma, s->w / DEG, want);
    for (int k = 0; k < 5; ++k) {
        double got[3];
        if (residual)
            power_residual(power_rule(node_counts[k]), &r, sigma, got, NULL);
        else
            power_trt_removed(power_rule(node_counts[k]), &m, &r, &g, t, sigma, got, NULL);
        double err = want > 0 ? fabs(got[0] - (double)want) / (double)want : fabs(got[0]);
        if (err > worst[residual][k]) worst[residual][k] = err;
        printf("  %d: %.1e", node_counts[k], err);
        if (node_counts[k] == (residual ? POWER_RESIDUAL_NODES : POWER_NODES))
            CHECK(err < 1e-6, "%d nodes: %.15g against %.15Lg", node_counts[k], got[0], want);
    }
    /* The table the model builds (power.h) at this theta: within 1e-9 of the
     * reference (where the power is not negligible beside the reference's own
     * Simpson error, 1e-13 of a clear fiber's). */
    power_table table;
    if (residual)
        power_table_residual_init(&table, eta, sigma);
    else
        power_table_removed_init(&table, eta, s->exact, &g, sigma);
    power_view view = power_table_view(&table);
    double v0 = power_table_eval(&view, fabs(td), cos(td), 1).p[0];
    double err = want > 1e-13L ? fabs(v0 - (double)want) / (double)want : 0.0;
    if (err > worst_table[residual]) worst_table[residual] = err;
    printf("  table: %.1e", err);
    CHECK(err < 1e-9, "table: %.15g against %.15Lg", v0, want);
    printf("\n");
}

int main(void)
{
    const double tds[] = {0, 20, 40, 45, 47, 48, 50, 55, 70, 85};
    const double sigmas[] = {0.0, 0.5, 3.0};
    const double widths[] = {10, 15, 25};
    for (int exact = 0; exact < 2; ++exact)
        for (size_t a = 0; a < sizeof tds / sizeof *tds; ++a)
            for (size_t b = 0; b < 3; ++b) {
                for (size_t c = 0; c < 3; ++c) {
                    setting s = {1.55L, tds[a] * DEG, sigmas[b], widths[c] * DEG, 0.3L, exact};
                    check_setting(&s, 0);
                }
                setting s = {1.55L, tds[a] * DEG, sigmas[b], 15 * DEG, 0.3L, exact};
                if (exact == 0) check_setting(&s, 1); /* the residual has no map */
            }
    /* Weak absorption: the residual's grazing feature. */
    const double weak[] = {1e-3, 1e-2, 0.05, 0.2};
    for (size_t b = 0; b < 4; ++b)
        for (size_t a = 0; a < 3; ++a) {
            setting s = {1.55L, tds[3 * a] * DEG, weak[b], 15 * DEG, 0.3L, 0};
            check_setting(&s, 1);
        }
    for (int kind = 0; kind < 2; ++kind) {
        printf("worst relative error, %s:", kind ? "residual" : "removed ");
        for (int k = 0; k < 5; ++k) printf("  %d nodes %.1e", node_counts[k], worst[kind][k]);
        printf("  the model's table %.1e\n", worst_table[kind]);
    }
    return check_finish("test_power");
}
