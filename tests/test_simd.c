/* The vector kernels (libmarschner/src/simd) against the scalar path, eval_item,
 * item by item: every instruction set this CPU runs, chosen through MARSCHNER_ISA
 * as a user would, over random and stiff inputs (theta at +-pi/2, phi at 0 and +-pi,
 * azimuths beyond a turn, the TRT caustic, eta near its bound and large, sigma_a 0
 * and huge), batch sizes that are and are not multiples of the block, lobes NULL
 * and not. The reference is the scalar path, which the other tests check against
 * the quad-precision model; the bounds are the ones docs/simd.md states. */
#define _POSIX_C_SOURCE 200112L /* setenv */
#include <stdlib.h>
#include <string.h>

#include <marschner/marschner.h>

#include "angles.h"
#include "check.h"
#include "eval_internal.h"
#include "exit_angle.h"
#include "isa.h"
#include "simd/kernels.h"
#include "model_internal.h"
#include "rng.h"

#define PI 3.14159265358979323846
#define N 4099 /* not a multiple of the block */

static double ti[N], pi_[N], tr[N], pr[N];
static double rgb[3 * N], lob[9 * N], rgb_nolobes[3 * N], ref[3 * N], ref_lob[9 * N];

static const char *const isas[] = {"sse2", "avx2", "avx512"};

/* Random and stiff directions; kind cycles over the stiff places. */
static void make_inputs(rng *r)
{
    for (int k = 0; k < N; ++k) {
        double e = pow(10.0, -rng_range(r, 1, 16)) * (rng_uniform(r) < 0.5 ? -1 : 1);
        ti[k] = rng_range(r, -PI / 2, PI / 2);
        tr[k] = rng_range(r, -PI / 2, PI / 2);
        pi_[k] = rng_range(r, -PI, PI);
        pr[k] = rng_range(r, -PI, PI);
        switch (k % 10) {
        case 0: ti[k] = (e > 0 ? 1 : -1) * (PI / 2 - fabs(e)); break;       /* theta_i at the pole */
        case 1: ti[k] = tr[k] = (e > 0 ? 1 : -1) * (PI / 2 - fabs(e)); break; /* along the fiber */
        case 2: ti[k] = -tr[k]; break;                                       /* the specular cone */
        case 3: pr[k] = pi_[k] + e; break;                                   /* phi near 0 */
        case 4: pr[k] = pi_[k] + PI - fabs(e); break;                        /* phi near pi */
        case 5: pr[k] = pi_[k] - PI + fabs(e); break;                        /* phi near -pi */
        case 6: pr[k] = rng_range(r, -4 * PI, 4 * PI); pi_[k] = rng_range(r, -2 * PI, 2 * PI); break;
        case 7: ti[k] = PI / 2; tr[k] = (e > 0 ? 1 : -1) * PI / 2; break;    /* fl(pi/2) itself */
        default: break;
        }
    }
}

/* Items 8 and 9 of every ten moved to within 1e-16..1e-1 of the TRT caustic's
 * azimuth phi_c of this eta at their theta_d (exit_cubic.c's map), where roots merge
 * and the glint peaks. */
static void aim_at_caustics(rng *r, double eta, int exact)
{
    for (int k = 8; k < N; k += 10) {
        for (int j = k; j < k + 2 && j < N; ++j) {
            double td = 0.5 * (tr[j] - ti[j]);
            refraction rf;
            refraction_init(&rf, eta, eta - 1.0, fabs(sin(td)), cos(td));
            exit_map em;
            exit_map_init(&em, &rf, 2, exact);
            if (!em.caustic) continue;
            double e = pow(10.0, -rng_range(r, 1, 16)) * (rng_uniform(r) < 0.5 ? -1 : 1);
            pr[j] = pi_[j] + (j == k ? em.phi_c : -em.phi_c) + e;
        }
    }
}

/* For the exact map: items 4 and 5 of every ten moved to within 1e-16..1e-1 of the
 * azimuth where TT's (4) or TRT's (5) path grazes the fiber (gamma = pi/2, |h| -> 1:
 * O = O(pi/2), exit_exact.c), from either side, where a root leaves its range. */
static void aim_at_edges(rng *r, double eta)
{
    for (int k = 4; k < N; k += 10) {
        for (int j = k; j < k + 2 && j < N; ++j) {
            double td = 0.5 * (tr[j] - ti[j]);
            refraction rf;
            refraction_init(&rf, eta, eta - 1.0, fabs(sin(td)), cos(td));
            exit_map em;
            int p = j == k ? 1 : 2;
            exit_map_init(&em, &rf, p, 1);
            double e = pow(10.0, -rng_range(r, 1, 16)) * (rng_uniform(r) < 0.5 ? -1 : 1);
            pr[j] = pi_[j] + p * PI + (rng_uniform(r) < 0.5 ? em.o_end : -em.o_end) + e;
        }
    }
}

/* The condition of a value v = K e^x in x's rounding: 1 + |x|. Every value here is
 * a product of such factors (M_p's Gaussian, the absorption e^(-sigma_a l),
 * Kajiya-Kay's sin^p = e^(p/2 ln sin^2)), whose exponents the kernel and libm round
 * differently by an ulp or so: a value of 1e-143 carries |x| ~ 330 of them.
 * Kajiya-Kay's R lobe is K_s e^x, and S = K_d + K_s e^x no more; the Marschner
 * model's x is bounded by |ln v| (every other factor is of order 1). */
static double kk_condition(const marschner_model_t *m, size_t k, int c)
{
    if (!m->kajiya_kay) return 1.0;
    double ks = m->params.kk_specular[c], spec = ref_lob[9 * k + 3 * MARSCHNER_LOBE_R + c];
    return spec > 0.0 && ks > 0.0 ? 1.0 + fabs(log(spec / ks)) : 1.0;
}

static double condition(const marschner_model_t *m, size_t k, int c, double s)
{
    if (m->kajiya_kay) return kk_condition(m, k, c);
    return s > 0.0 && s < 1.0 ? 1.0 - log(s) : 1.0;
}

/* The exact map's roots are resolved to the rounding of O, a few ulp of pi, in
 * either path, so u = pi/2 - |gamma| to dO / |dphi/dgamma|: N_p's relative
 * difference from that is dO (1 / (|slope| cos gamma) + 1 / slope^2), from
 * cos gamma = sin u and from the slope (|d slope/du| <= 4) — large only where a path
 * grazes (cos gamma -> 0) or at a caustic (slope -> 0). The largest over lobe p's
 * roots (eval_item's own map, exit_map_roots); 0 for the cubic. */
static double root_allowance(const marschner_model_t *m, size_t k, int p)
{
    if (!m->exact || p == MARSCHNER_LOBE_R) return 0.0;
    double sin_n, cos_n;
    refraction_angle(0, ti[k], tr[k], &sin_n, &cos_n);
    refraction rf;
    refraction_init(&rf, m->params.eta, m->params.eta - 1.0, sin_n, cos_n);
    azimuth az = relative_azimuth(reduce_angle(pi_[k]), reduce_angle(pr[k]));
    exit_map em;
    exit_map_init(&em, &rf, p, 1);
    double roots[EXIT_MAX_ROOTS], cos_roots[EXIT_MAX_ROOTS], worst = 0.0;
    int n = exit_map_roots(&em, az.phi, roots, cos_roots);
    /* Each path's O within 8 ulp of pi (two asin of an argument an ulp apart, times
     * 2p, less pi), so the two differ by up to 16. */
    const double d_o = 16.0 * 4.440892098500626e-16;
    for (int j = 0; j < n; ++j) {
        double slope = fabs(exit_map_slope(&em, roots[j], cos_roots[j]));
        worst = fmax(worst, d_o * (1.0 / (slope * cos_roots[j]) + 4.0 / (slope * slope)));
    }
    return worst;
}

/* Max over items of |kernel - scalar| / max(|scalar|, floor), rgb and lobes, each
 * divided by its condition (kk_condition). */
/* Items of the last compare whose S or lobes differ from eval_item's in any bit. */
static size_t bits_differ;

static double compare(const marschner_model_t *m, size_t n, double floor, double *worst_caustic)
{
    for (size_t k = 0; k < n; ++k)
        eval_item(m, ti[k], pi_[k], tr[k], pr[k], ref + 3 * k, ref_lob + 9 * k, NULL);
    eval_block(m, n, ti, pi_, tr, pr, rgb, lob);
    eval_block(m, n, ti, pi_, tr, pr, rgb_nolobes, NULL);
    bits_differ = 0;
    for (size_t k = 0; k < n; ++k)
        bits_differ += memcmp(rgb + 3 * k, ref + 3 * k, 3 * sizeof(double)) != 0 ||
                       memcmp(lob + 9 * k, ref_lob + 9 * k, 9 * sizeof(double)) != 0;
    double worst = 0.0;
    size_t at = 0;
    for (size_t k = 0; k < n; ++k) {
        /* The bare TRT lobe at the caustic apart (worst_caustic not NULL): run_config. */
        double *w = worst_caustic && k % 10 >= 8 ? worst_caustic : &worst;
        double allow[MARSCHNER_LOBE_COUNT], allow_s = 0.0;
        for (int p = 0; p < MARSCHNER_LOBE_COUNT; ++p) {
            allow[p] = root_allowance(m, k, p);
            allow_s = fmax(allow_s, allow[p]); /* S's relative difference is at most its lobes' */
        }
        for (int c = 0; c < 3; ++c) {
            /* The same kernel with lobes NULL writes the same S. */
            CHECK(rgb[3 * k + c] == rgb_nolobes[3 * k + c], "item %zu: lobes NULL changes S", k);
            double s = ref[3 * k + c], v = rgb[3 * k + c];
            CHECK(isfinite(v) && v >= 0.0, "item %zu: S = %g", k, v);
            double e = fabs(v - s) / fmax(fabs(s), floor);
            e = fmax(e - allow_s, 0.0) / condition(m, k, c, s);
            if (!(e <= *w)) *w = e, at = k;
        }
        for (int j = 0; j < 9; ++j) {
            double s = ref_lob[9 * k + j], v = lob[9 * k + j];
            double e = fabs(v - s) / fmax(fabs(s), floor);
            e = fmax(e - allow[j / 3], 0.0) / condition(m, k, j % 3, s);
            if (!(e <= *w)) *w = e, at = k;
        }
    }
    if (worst > 0.0 && n == N && getenv("TEST_SIMD_VERBOSE"))
        printf("    worst at item %zu: ti %.17g pi %.17g tr %.17g pr %.17g\n", at, ti[at], pi_[at],
               tr[at], pr[at]);
    return worst;
}

/* Creates the model under MARSCHNER_ISA = isa; NULL (and a note) where this CPU or
 * build lacks it. */
static marschner_model_t *model_on(const marschner_params_t *p, const char *isa, int expect_kernel)
{
    setenv("MARSCHNER_ISA", isa, 1);
    marschner_model_t *m = NULL;
    marschner_result_t rc = marschner_model_create(p, &m);
    unsetenv("MARSCHNER_ISA");
    CHECK(rc == MARSCHNER_SUCCESS, "model_create: %s", marschner_result_message(rc));
    if (rc != MARSCHNER_SUCCESS) return NULL;
    if (expect_kernel && strcmp(m->isa, isa) != 0) {
        marschner_model_destroy(m);
        return NULL;
    }
    return m;
}

typedef struct config {
    const char *name;
    marschner_params_t params;
    double bound; /* relative, docs/simd.md */
    double caustic_bound; /* > 0: the bound for the items aimed at the caustic */
    double floor; /* S below it is compared at this scale */
    int exact;    /* the exact map: its caustics and grazing edges aimed at */
    /* Every formula the kernel runs is the scalar path's own (docs/model.md): the
     * same bits, item by item, on every ISA. */
    int same_bits;
    /* Batches narrower than a vector take the scalar loop (dispatch.c): the cubic
     * and Kajiya-Kay kernels with the scalar path's bits; the exact one, whose single
     * item costs the same either way, keeps every batch. */
    int scalar_small;
} config;

static int isas_run = 0;

/* The sampler on a kernel's model against the scalar path's (MARSCHNER_ISA=scalar):
 * its proposal and density run in lanes (pdf_kernel.c) over the azimuths the eval
 * kernel found, in proposal.c's operations. Counts the items whose pdf (of every
 * input pair, and of a sample batch) or draw differ in their bits; *weights those
 * whose weight does, *worst_weight the largest relative difference of one (S's own:
 * the weight is S' cos theta_i / pdf). */
static size_t sampler_differs(const marschner_model_t *scalar, const marschner_model_t *m,
                              size_t *weights, double *worst_weight)
{
    static double u[4 * N], pdf_s[N], pdf_k[N], ti_s[N], pi_s[N], ti_k[N], pi_k[N],
        w_s[3 * N], w_k[3 * N];
    rng r = {77};
    for (size_t k = 0; k < 4 * N; ++k) u[k] = rng_uniform(&r);
    CHECK(marschner_pdf_angles_batch(scalar, N, ti, pi_, tr, pr, pdf_s) == MARSCHNER_SUCCESS &&
              marschner_pdf_angles_batch(m, N, ti, pi_, tr, pr, pdf_k) == MARSCHNER_SUCCESS,
          "pdf_angles_batch");
    size_t differ = 0;
    for (size_t k = 0; k < N; ++k) differ += memcmp(&pdf_s[k], &pdf_k[k], 8) != 0;
    CHECK(marschner_sample_angles_batch(scalar, N, tr, pr, u, ti_s, pi_s, pdf_s, w_s) ==
                  MARSCHNER_SUCCESS &&
              marschner_sample_angles_batch(m, N, tr, pr, u, ti_k, pi_k, pdf_k, w_k) ==
                  MARSCHNER_SUCCESS,
          "sample_angles_batch");
    *weights = 0;
    *worst_weight = 0.0;
    for (size_t k = 0; k < N; ++k) {
        differ += memcmp(&ti_s[k], &ti_k[k], 8) != 0 || memcmp(&pi_s[k], &pi_k[k], 8) != 0 ||
                  memcmp(&pdf_s[k], &pdf_k[k], 8) != 0;
        *weights += memcmp(&w_s[3 * k], &w_k[3 * k], 24) != 0;
        for (int c = 0; c < 3; ++c) {
            double a = w_s[3 * k + c], b = w_k[3 * k + c];
            if (a != b) *worst_weight = fmax(*worst_weight, fabs(a - b) / fmax(fabs(a), 1e-300));
        }
    }
    return differ;
}

static void run_config(const config *cfg)
{
    rng r = {20261218};
    make_inputs(&r);
    if (cfg->params.kind == MARSCHNER_KIND_MARSCHNER) aim_at_caustics(&r, cfg->params.eta, cfg->exact);
    if (cfg->exact) aim_at_edges(&r, cfg->params.eta);
    /* The scalar cap gives the scalar loop itself. */
    marschner_model_t *scalar = model_on(&cfg->params, "scalar", 0);
    if (scalar)
        CHECK(scalar->block_kernel == NULL && scalar->proposal_kernel == NULL &&
                  !strcmp(scalar->isa, "scalar"),
              "%s: MARSCHNER_ISA=scalar still picks %s", cfg->name, scalar->isa);
    int marschner_lobes = cfg->params.kind == MARSCHNER_KIND_MARSCHNER;
    for (size_t i = 0; i < sizeof isas / sizeof isas[0]; ++i) {
        marschner_model_t *m = model_on(&cfg->params, isas[i], 1);
        if (!m) {
            printf("  %-28s %-7s no kernel on this CPU, ISA or build: skipped\n", cfg->name, isas[i]);
            /* Every configuration listed here has AVX2 and AVX-512 kernels (dispatch.c):
             * where the CPU runs the ISA, a scalar fallback would compare the scalar
             * path with itself. */
            CHECK(strcmp(isas[i], "sse2") == 0 || isa_unavailable(isas[i]) != NULL,
                  "%s: no %s kernel on a CPU that runs %s", cfg->name, isas[i], isas[i]);
            continue;
        }
        ++isas_run;
        /* A kernel that gives the scalar path's bits leaves batches narrower than a
         * vector to it (dispatch.c); any other runs every batch. */
        size_t width = !strcmp(isas[i], "avx512") ? 8 : !strcmp(isas[i], "avx2") ? 4 : 2;
        CHECK(m->scalar_below == (cfg->scalar_small ? width : 0),
              "%s on %s: batches below %zu take the scalar loop", cfg->name, isas[i],
              m->scalar_below);
        static const size_t sizes[] = {1, 2, 31, 32, 33, 100, N};
        double worst = 0.0, worst_caustic = 0.0;
        size_t differ = 0;
        for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; ++s) {
            double e = compare(m, sizes[s], cfg->floor, cfg->caustic_bound > 0 ? &worst_caustic : NULL);
            worst = fmax(worst, e);
            differ += bits_differ;
        }
        if (cfg->same_bits) {
            printf("  %-28s %-7s items not bit-identical to scalar: %zu\n", cfg->name, isas[i],
                   differ);
            CHECK(differ == 0, "%s on %s: %zu items differ from the scalar path in their bits",
                  cfg->name, isas[i], differ);
        }
        if (marschner_lobes && scalar) {
            /* Draws and pdfs are the scalar path's bits in every configuration; the
             * weights wherever S is (same_bits), else within S's bound. */
            CHECK(m->proposal_kernel != NULL, "%s on %s: the proposal has no kernel", cfg->name,
                  isas[i]);
            size_t weights;
            double worst_weight;
            size_t sampler = sampler_differs(scalar, m, &weights, &worst_weight);
            printf("  %-28s %-7s sampler items (pdf; draw, pdf) not bit-identical to scalar: "
                   "%zu; weights %zu, within %.3g\n", cfg->name, isas[i], sampler, weights,
                   worst_weight);
            CHECK(sampler == 0, "%s on %s: %zu sampler items differ from the scalar path",
                  cfg->name, isas[i], sampler);
            if (cfg->same_bits)
                CHECK(weights == 0, "%s on %s: %zu weights differ from the scalar path",
                      cfg->name, isas[i], weights);
            else
                CHECK(worst_weight <= cfg->bound, "%s on %s: a weight %g from the scalar path's",
                      cfg->name, isas[i], worst_weight);
        }
        printf("  %-28s %-7s max relative difference to scalar %.3g (bound %.3g)\n", cfg->name,
               isas[i], worst, cfg->bound);
        CHECK(worst <= cfg->bound, "%s on %s: %g > %g", cfg->name, isas[i], worst, cfg->bound);
        if (cfg->caustic_bound > 0) {
            printf("  %-28s %-7s   at the caustic %.3g (bound %.3g)\n", cfg->name, isas[i],
                   worst_caustic, cfg->caustic_bound);
            CHECK(worst_caustic <= cfg->caustic_bound, "%s on %s at the caustic: %g > %g",
                  cfg->name, isas[i], worst_caustic, cfg->caustic_bound);
        }
        marschner_model_destroy(m);
    }
    marschner_model_destroy(scalar);
}

int main(void)
{
    static config kk[3]; /* zeroed: every field a config does not set is 0 */
    double exponents[3] = {1.0, 40.0, 1e4};
    for (int k = 0; k < 3; ++k) {
        config *c = &kk[k];
        MARSCHNER_PARAMS_INIT(&c->params);
        c->params.kind = MARSCHNER_KIND_KAJIYA_KAY;
        c->params.kk_exponent = exponents[k];
        c->name = k == 0 ? "kajiya-kay p=1" : k == 1 ? "kajiya-kay p=40" : "kajiya-kay p=1e4";
        /* pow(x, p/2) amplifies x's relative rounding p/2 times, and e^y that of y
         * |y| times (kk_condition; docs/simd.md). */
        c->bound = 1e-15 * (4.0 + 0.5 * exponents[k]);
        c->caustic_bound = 0.0;
        c->floor = 1e-300;
        c->same_bits = c->scalar_small = 1; /* kajiya_kay.h */
        run_config(c);
    }
    /* The cubic circular fiber: default, glints off, lobe subsets, eta near its bound
     * and large, sigma_a 0 and huge, narrow lobes. */
    static config cubic[17];
    int nc = 0;
    for (int k = 0; k < 17; ++k) {
        config *c = &cubic[nc++];
        marschner_params_t *p = &c->params;
        MARSCHNER_PARAMS_INIT(p);
        p->eccentricity = 1.0;
        /* Measured up to 9e-14 (eta 1e3) with the condition above (docs/simd.md). */
        c->bound = 2e-13;
        c->caustic_bound = 0.0;
        c->floor = 1e-300;
        switch (k) {
        case 0: c->name = "cubic default"; break;
        case 1:
            /* The bare TRT lobe is infinite at the caustic; both paths floor the slope
             * at sqrt(eps), where the double root is resolved only to sqrt(eps): the
             * value there is rounding in either path, its difference of order
             * eps / slope^2 (measured 3.9e-3). */
            c->name = "cubic glints off";
            p->features &= ~(uint32_t)MARSCHNER_FEATURE_GLINTS;
            c->caustic_bound = 1e-2;
            break;
        case 2: c->name = "cubic R only"; p->features = MARSCHNER_FEATURE_R; break;
        case 3: c->name = "cubic TT+TRT"; p->features &= ~(uint32_t)MARSCHNER_FEATURE_R; break;
        case 4: c->name = "cubic eta 1.16"; p->eta = 1.16; break;
        case 5: c->name = "cubic eta 3"; p->eta = 3.0; break;
        case 6: c->name = "cubic eta 1e3"; p->eta = 1e3; break;
        case 7: c->name = "cubic sigma_a 0"; p->sigma_a[0] = p->sigma_a[1] = p->sigma_a[2] = 0.0; break;
        case 8: c->name = "cubic sigma_a 1e6, inf"; p->sigma_a[0] = 1e6; p->sigma_a[1] = INFINITY; break;
        case 9: c->name = "cubic beta 1e-3, k_G 5"; p->beta[0] = 1e-3; marschner_params_tie_lobes(p); p->glint_scale = 5; break;
        case 10: /* the power tables at absorptions that empty a channel */
            c->name = "cubic CONSERVE+RESIDUAL, sigma_a inf, 1e6, 3";
            p->glint_mode = MARSCHNER_GLINT_CONSERVE;
            p->features |= MARSCHNER_FEATURE_RESIDUAL;
            p->sigma_a[0] = INFINITY;
            p->sigma_a[1] = 1e6;
            p->sigma_a[2] = 3.0;
            break;
        case 11: c->name = "cubic residual"; p->features |= MARSCHNER_FEATURE_RESIDUAL; break;
        case 12:
            c->name = "cubic CONSERVE, glints off";
            p->glint_mode = MARSCHNER_GLINT_CONSERVE;
            p->features &= ~(uint32_t)MARSCHNER_FEATURE_GLINTS;
            c->caustic_bound = 1e-2; /* the bare lobe, as "glints off" */
            break;
        case 13: c->name = "cubic d'Eon"; p->longitudinal = MARSCHNER_LONGITUDINAL_DEON; break;
        case 14: c->name = "cubic CONSERVE"; p->glint_mode = MARSCHNER_GLINT_CONSERVE; break;
        case 15:
            c->name = "cubic d'Eon+CONSERVE+RESIDUAL";
            p->longitudinal = MARSCHNER_LONGITUDINAL_DEON;
            p->glint_mode = MARSCHNER_GLINT_CONSERVE;
            p->features |= MARSCHNER_FEATURE_RESIDUAL;
            break;
        case 16:
            c->name = "cubic d'Eon, beta 1e-3";
            p->longitudinal = MARSCHNER_LONGITUDINAL_DEON;
            p->beta[0] = 1e-3;
            marschner_params_tie_lobes(p);
            break;
        }
        /* With the Gaussian M_p the cubic kernel is the scalar path's formulas
         * throughout; d'Eon's i0e rounds once per product with FMA in the kernels
         * (longitudinal.h), twice on the scalar path. */
        c->same_bits = c->scalar_small = p->longitudinal == MARSCHNER_LONGITUDINAL_GAUSSIAN;
        run_config(c);
    }
    /* The exact map on the circular fiber: the same configurations, and the places
     * where its roots are stiff (the caustic, the grazing edges: aim_at_edges). */
    static config exact[14];
    for (int k = 0; k < 14; ++k) {
        config *c = &exact[k];
        marschner_params_t *p = &c->params;
        MARSCHNER_PARAMS_INIT(p);
        p->azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
        p->eccentricity = 1.0;
        c->exact = 1;
        /* Measured up to 2e-14 before both paths took one iteration (docs/simd.md). */
        c->bound = 2e-13;
        c->caustic_bound = 0.0;
        c->floor = 1e-300;
        switch (k) {
        case 0: c->name = "exact default"; break;
        case 1:
            /* The bare lobe at the caustic, as "cubic glints off". */
            c->name = "exact glints off";
            p->features &= ~(uint32_t)MARSCHNER_FEATURE_GLINTS;
            c->caustic_bound = 1e-2;
            break;
        case 2: c->name = "exact R only"; p->features = MARSCHNER_FEATURE_R; break;
        case 3: c->name = "exact TT+TRT"; p->features &= ~(uint32_t)MARSCHNER_FEATURE_R; break;
        case 4: c->name = "exact eta 1.16"; p->eta = 1.16; break;
        case 5: c->name = "exact eta 3"; p->eta = 3.0; break;
        case 6: c->name = "exact eta 1e3"; p->eta = 1e3; break;
        case 7: c->name = "exact sigma_a 0"; p->sigma_a[0] = p->sigma_a[1] = p->sigma_a[2] = 0.0; break;
        case 8: c->name = "exact sigma_a 1e6, inf"; p->sigma_a[0] = 1e6; p->sigma_a[1] = INFINITY; break;
        case 9: c->name = "exact beta 1e-3, k_G 5"; p->beta[0] = 1e-3; marschner_params_tie_lobes(p); p->glint_scale = 5; break;
        case 10: c->name = "exact residual"; p->features |= MARSCHNER_FEATURE_RESIDUAL; break;
        case 11: c->name = "exact d'Eon"; p->longitudinal = MARSCHNER_LONGITUDINAL_DEON; break;
        case 12: c->name = "exact CONSERVE"; p->glint_mode = MARSCHNER_GLINT_CONSERVE; break;
        case 13:
            c->name = "exact d'Eon+CONSERVE+RESIDUAL";
            p->longitudinal = MARSCHNER_LONGITUDINAL_DEON;
            p->glint_mode = MARSCHNER_GLINT_CONSERVE;
            p->features |= MARSCHNER_FEATURE_RESIDUAL;
            break;
        }
        /* The exact map, its caustic and its roots' iteration are exit_exact_map.h's
         * in both paths: the same bits with the Gaussian M_p, as the cubic. */
        c->same_bits = p->longitudinal == MARSCHNER_LONGITUDINAL_GAUSSIAN;
        run_config(c);
    }
    /* What the kernels do not cover stays on the scalar loop, whatever the ISA: the
     * traced ellipse of exact mode, and the cubic ellipse (its TRT power the traced
     * ellipse's, power.h). */
    for (int k = 0; k < 2; ++k) {
        marschner_params_t p;
        MARSCHNER_PARAMS_INIT(&p);
        p.azimuthal = k == 0 ? MARSCHNER_AZIMUTHAL_EXACT : MARSCHNER_AZIMUTHAL_CUBIC;
        p.eccentricity = 0.8;
        marschner_model_t *m = NULL;
        marschner_model_create(&p, &m);
        CHECK(m && m->block_kernel == NULL && !strcmp(m->isa, "scalar"),
              "the %s ellipse has no kernel", k == 0 ? "exact" : "cubic");
        marschner_model_destroy(m);
    }
    /* Without the variable the widest path: the same as the widest that ran above. */
    marschner_model_t *m = NULL;
    marschner_model_create(&kk[1].params, &m);
    printf("  dispatched path without MARSCHNER_ISA: %s\n", m->isa);
    marschner_model_destroy(m);
    printf("  %d (configuration, ISA) pairs run\n", isas_run);
    /* tests/isa.h's copy of dispatch.c's rule, by which the per-ISA reruns skip,
     * says yes to an ISA exactly where MARSCHNER_ISA gets its kernel table, and its
     * widest is the path without the variable. */
    const char *all[] = {"scalar", "sse2", "avx2", "avx512"};
    for (int k = 0; k < 4; ++k) {
        setenv("MARSCHNER_ISA", all[k], 1);
        const simd_kernels *kt = simd_kernels_for_cpu();
        unsetenv("MARSCHNER_ISA");
        const char *got = kt ? kt->isa : "scalar";
        CHECK((strcmp(got, all[k]) == 0) == (isa_unavailable(all[k]) == NULL),
              "MARSCHNER_ISA=%s gives %s, tests/isa.h says %s", all[k], got,
              isa_unavailable(all[k]) ? isa_unavailable(all[k]) : "available");
    }
    const simd_kernels *widest = simd_kernels_for_cpu();
    CHECK(!strcmp(widest ? widest->isa : "scalar", isa_widest()),
          "the dispatched kernels are %s, tests/isa.h's widest %s",
          widest ? widest->isa : "scalar", isa_widest());
    printf("  tests/isa.h agrees with dispatch.c: widest %s\n", isa_widest());
    return check_finish("test_simd");
}
