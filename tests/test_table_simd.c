/* A table's vector path (libmarschner/src/simd/table_kernel.c) against its scalar
 * path, table_item, item by item: every instruction set this CPU runs, chosen through
 * MARSCHNER_ISA when the table is made, as a user would. The reference is the same
 * table made with MARSCHNER_ISA=scalar (table_item's loop, which test_table checks
 * against the model); the bound is the one docs/tables-baked.md states. Inputs are
 * random and stiff: |theta_d| at the table's ends and at fl(pi/2), theta at +-fl(pi/2),
 * phi at 0 and +-pi, azimuths beyond a turn, narrow lobes (M_p to 1e-300 and 0).
 * Also: an item's value does not depend on its batch (single item, prefixes and
 * lobes NULL bit for bit), and a bad item anywhere gives the scalar path's result
 * code and first bad index and writes nothing. */
#define _POSIX_C_SOURCE 200112L /* setenv */
#include <stdlib.h>
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"
#include "rng.h"
#include "simd/table_kernel.h"

#define PI 3.14159265358979323846
#define HALF_PI 1.5707963267948966 /* fl(pi/2) */
#define N 4099                     /* not a multiple of the block */
/* |v - v_scalar| / v_scalar / (1 + |ln v_scalar|): cos theta_d's sin and M_p's exp
 * are vmath.h's (1 ulp) against libm's; the interpolation is the same operations. */
#define BOUND 1e-13

static double ti[N], pi_[N], tr[N], pr[N];
static double rgb[3 * N], lob[9 * N], ref[3 * N], ref_lob[9 * N], one[12];

static const char *const isas[] = {"sse2", "avx2", "avx512"};

/* Random items in the table's range [lo, hi] of |theta_d|, and the stiff places. */
static void make_inputs(rng *r, double lo, double hi)
{
    for (int k = 0; k < N; ++k) {
        double e = pow(10.0, -rng_range(r, 1, 16)) * (rng_uniform(r) < 0.5 ? -1 : 1);
        double td = rng_range(r, lo, hi) * (rng_uniform(r) < 0.5 ? -1 : 1);
        double room = HALF_PI - fabs(td), th = rng_range(r, -room, room);
        ti[k] = th - td;
        tr[k] = th + td;
        /* Rounding of th -+ td may leave the range: then on the specular cone. */
        double got = fabs(0.5 * (tr[k] - ti[k]));
        if (!(got >= lo && got <= hi && fabs(ti[k]) <= HALF_PI && fabs(tr[k]) <= HALF_PI)) {
            ti[k] = -td;
            tr[k] = td;
        }
        pi_[k] = rng_range(r, -PI, PI);
        pr[k] = rng_range(r, -PI, PI);
        switch (k % 12) {
        case 0: ti[k] = -lo; tr[k] = lo; break;                            /* the range's ends */
        case 1: ti[k] = hi; tr[k] = -hi; break;
        case 2: ti[k] = -nextafter(hi, 0.0); tr[k] = nextafter(hi, 0.0); break;
        case 3: pr[k] = pi_[k] + e; break;                                 /* phi near 0 */
        case 4: pi_[k] = 0.0; pr[k] = rng_uniform(r) < 0.5 ? PI : -PI; break; /* phi = +-pi */
        case 5: pr[k] = pi_[k] + PI - fabs(e); break;                      /* near +-pi */
        case 6: pr[k] = pi_[k] - PI + fabs(e); break;
        case 7: pr[k] = rng_range(r, -1e3, 1e3); pi_[k] = rng_range(r, -4 * PI, 4 * PI); break;
        case 8: pi_[k] = 2 * PI; pr[k] = (rng_uniform(r) < 0.5 ? -4 : 4) * PI + e; break;
        case 9: pi_[k] = 0.0; pr[k] = 0.0; break;
        default: break;
        }
    }
}

static double condition(double s) { return s > 0.0 && s < 1.0 ? 1.0 - log(s) : 1.0; }

/* Max over items and values of the relative difference to the scalar table, divided
 * by its condition; checks the single item and prefix batches bit for bit. */
static double compare(marschner_table_t *scalar, marschner_table_t *vec, const char *name)
{
    CHECK(marschner_table_eval_angles_batch(scalar, N, ti, pi_, tr, pr, ref, ref_lob) ==
              MARSCHNER_SUCCESS, "%s: scalar eval", name);
    CHECK(marschner_table_eval_angles_batch(vec, N, ti, pi_, tr, pr, rgb, lob) ==
              MARSCHNER_SUCCESS, "%s: vector eval", name);
    double worst = 0.0;
    for (int k = 0; k < N; ++k) {
        for (int j = 0; j < 12; ++j) {
            double s = j < 3 ? ref[3 * k + j] : ref_lob[9 * k + j - 3];
            double v = j < 3 ? rgb[3 * k + j] : lob[9 * k + j - 3];
            CHECK(isfinite(v) && v >= 0.0, "%s: item %d value %d = %g", name, k, j, v);
            double e = fabs(v - s) / fmax(fabs(s), 1e-300) / condition(s);
            if (!(e <= worst)) worst = e;
        }
    }
    /* An item alone is the same item in the batch, to the bit (every 7th: 586). */
    int same = 1;
    for (int k = 0; k < N; k += 7) {
        marschner_table_eval_angles_batch(vec, 1, ti + k, pi_ + k, tr + k, pr + k, one, one + 3);
        same &= !memcmp(one, rgb + 3 * k, 3 * sizeof(double)) &&
                !memcmp(one + 3, lob + 9 * k, 9 * sizeof(double));
    }
    CHECK(same, "%s: a single item differs from the batch's", name);
    /* Prefixes of the batch (within, at and past a block), and lobes NULL. */
    static const size_t sizes[] = {2, 31, 32, 33, 100, N};
    static double part[3 * N], part_lob[9 * N];
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; ++s) {
        size_t n = sizes[s];
        marschner_table_eval_angles_batch(vec, n, ti, pi_, tr, pr, part, s % 2 ? NULL : part_lob);
        CHECK(!memcmp(part, rgb, 3 * n * sizeof(double)) &&
                  (s % 2 || !memcmp(part_lob, lob, 9 * n * sizeof(double))),
              "%s: a batch of %zu differs from the prefix of %d", name, n, N);
    }
    return worst;
}

/* A bad item at several places: the same result code, first bad index and nothing
 * written, as on the scalar path. */
static void check_errors(marschner_table_t *scalar, marschner_table_t *vec, double lo,
                         const char *name)
{
    static const int at[] = {0, 5, 31, 32, 33, 81, N - 1};
    for (size_t a = 0; a < sizeof at / sizeof at[0]; ++a)
        for (int kind = 0; kind < 5; ++kind) {
            int k = at[a];
            double save[4] = {ti[k], pi_[k], tr[k], pr[k]};
            switch (kind) {
            case 0: ti[k] = NAN; break;
            case 1: pr[k] = INFINITY; break;
            case 2: tr[k] = nextafter(HALF_PI, 4.0); break;
            case 3: pi_[k] = -NAN; break;
            case 4: /* outside the range (where it has a lower end): |theta_d| < lo */
                ti[k] = -0.5 * lo;
                tr[k] = 0.5 * lo;
                break;
            }
            if (kind == 4 && lo == 0.0) { ti[k] = save[0], tr[k] = save[2]; continue; }
            for (int j = 0; j < 3 * N; ++j) rgb[j] = 7.0;
            marschner_result_t want = marschner_table_eval_angles_batch(scalar, N, ti, pi_, tr,
                                                                        pr, ref, NULL);
            marschner_result_t got = marschner_table_eval_angles_batch(vec, N, ti, pi_, tr, pr,
                                                                       rgb, lob);
            size_t bad_want = 0, bad_got = 1;
            marschner_result_t cw =
                marschner_table_check_angles_batch(scalar, N, ti, pi_, tr, pr, &bad_want);
            marschner_result_t cg = marschner_table_check_angles_batch(vec, N, ti, pi_, tr, pr, &bad_got);
            int untouched = 1;
            for (int j = 0; j < 3 * N; ++j) untouched &= rgb[j] == 7.0;
            CHECK(want != MARSCHNER_SUCCESS && got == want && cg == cw && bad_got == bad_want &&
                      bad_got == (size_t)k && untouched,
                  "%s: bad item %d of kind %d: %s (scalar %s), index %zu (scalar %zu), %s", name, k,
                  kind, marschner_result_name(got), marschner_result_name(want), bad_got, bad_want,
                  untouched ? "nothing written" : "written");
            ti[k] = save[0], pi_[k] = save[1], tr[k] = save[2], pr[k] = save[3];
        }
}

static marschner_table_t *table_on(const char *isa, const marschner_model_t *m,
                                   const marschner_table_desc_t *d)
{
    setenv("MARSCHNER_ISA", isa, 1);
    marschner_table_t *t = NULL;
    marschner_result_t rc = marschner_table_create(m, d, &t);
    unsetenv("MARSCHNER_ISA");
    CHECK(rc == MARSCHNER_SUCCESS, "table_create: %s", marschner_result_message(rc));
    return t;
}

typedef struct config {
    const char *name;
    marschner_params_t params;
    marschner_table_desc_t desc;
    int vector; /* 1: the vector path takes it; 0: it stays on table_item */
} config;

static int pairs_run = 0;

static void run_config(const config *c)
{
    marschner_model_t *m = NULL;
    CHECK(marschner_model_create(&c->params, &m) == MARSCHNER_SUCCESS, "%s: model", c->name);
    if (!m) return;
    rng r = {20261218};
    make_inputs(&r, c->desc.theta_d_min, c->desc.theta_d_max);
    marschner_table_t *scalar = table_on("scalar", m, &c->desc);
    CHECK(scalar && !strcmp(table_isa(scalar), "scalar"), "%s: MARSCHNER_ISA=scalar picks %s",
          c->name, scalar ? table_isa(scalar) : "nothing");
    for (size_t i = 0; i < sizeof isas / sizeof isas[0] && scalar; ++i) {
        marschner_table_t *t = table_on(isas[i], m, &c->desc);
        if (!t) continue;
        if (!c->vector) {
            CHECK(!strcmp(table_isa(t), "scalar"), "%s: has no vector path, got %s", c->name,
                  table_isa(t));
        } else if (strcmp(table_isa(t), isas[i]) != 0) {
            printf("  %-26s %-7s not on this CPU or build: skipped\n", c->name, isas[i]);
        } else {
            ++pairs_run;
            double worst = compare(scalar, t, c->name);
            printf("  %-26s %-7s max relative difference to table_item %.3g (bound %.3g)\n",
                   c->name, isas[i], worst, BOUND);
            CHECK(worst <= BOUND, "%s on %s: %g > %g", c->name, isas[i], worst, BOUND);
            check_errors(scalar, t, c->desc.theta_d_min, c->name);
        }
        marschner_table_destroy(t);
    }
    marschner_table_destroy(scalar);
    marschner_model_destroy(m);
}

int main(void)
{
    static config cs[8];
    int n = 0;
    for (int k = 0; k < 8; ++k) {
        config *c = &cs[n++];
        MARSCHNER_PARAMS_INIT(&c->params);
        MARSCHNER_TABLE_DESC_INIT(&c->desc);
        c->desc.tolerance = 1e-1;
        c->vector = 1;
        switch (k) {
        case 0: c->name = "default, tolerance 1e-1"; break;
        case 1:
            c->name = "7x13 grid, theta_d 0.1..1.3";
            c->desc.theta_d_count = 7;
            c->desc.phi_count = 13;
            c->desc.theta_d_min = 0.1;
            c->desc.theta_d_max = 1.3;
            break;
        case 2:
            c->name = "R only";
            c->params.features = MARSCHNER_FEATURE_R;
            c->desc.lobes = MARSCHNER_FEATURE_R;
            break;
        case 3:
            c->name = "TT+TRT, exact Snell";
            c->params.features &= ~(uint32_t)MARSCHNER_FEATURE_R;
            c->params.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
            c->desc.lobes = MARSCHNER_FEATURE_TT | MARSCHNER_FEATURE_TRT;
            break;
        case 4:
            c->name = "beta 1e-3, alpha 0.2";
            c->params.beta[0] = 1e-3;
            c->params.alpha[0] = 0.2;
            marschner_params_tie_lobes(&c->params);
            c->desc.theta_d_count = 9;
            c->desc.phi_count = 33;
            break;
        case 5:
            c->name = "2x2 grid";
            c->desc.theta_d_count = 2;
            c->desc.phi_count = 2;
            break;
        case 6:
            c->name = "d'Eon's M_p";
            c->params.longitudinal = MARSCHNER_LONGITUDINAL_DEON;
            c->desc.theta_d_count = 9;
            c->desc.phi_count = 33;
            c->vector = 0;
            break;
        case 7:
            c->name = "R not tabulated";
            c->desc.lobes = MARSCHNER_FEATURE_TT | MARSCHNER_FEATURE_TRT;
            c->vector = 0;
            break;
        }
        run_config(c);
    }
    printf("  %d (configuration, ISA) pairs run\n", pairs_run);
    return check_finish("test_table_simd");
}
