/* params.h's size rule, for every struct that begins with its size, at every
 * released size: the structs below are copied from the released headers as each
 * release declared them (a caller compiled against that header passes their
 * sizeof), and the byte counts are the x86-64 layouts worked out by hand.
 * - Each accepted size: init writes the defaults into the fields it covers and
 *   not one byte past them; create reads exactly those fields (the rest get the
 *   defaults, whatever the caller's bytes hold there); get_params / get_info write
 *   exactly those bytes.
 * - A size between two releases reads the fields it covers whole; a size below
 *   the first release's or above sizeof is refused with nothing written.
 * - sizeof equals the latest documented size (explicit padding).
 * - A 1.2-sized params with features = 63 is refused as 1.2 refused it (the 1.2
 *   model, README): RESIDUAL is a 1.3 bit.
 * The scene, plan info, table desc and table info came in 1.2 and did not change
 * in 1.3, so their 1.2 sizes are their 1.3 sizes. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"

/* marschner_params_t as 1.0, 1.1, 1.2 and 1.3 declared it. */
typedef struct params_1_0 {
    size_t size;
    double eta, sigma_a[3], eccentricity, alpha[3], beta[3];
    double glint_scale, glint_width, glint_fade, glint_limit;
} params_1_0;
typedef struct params_1_1 {
    size_t size;
    double eta, sigma_a[3], eccentricity, alpha[3], beta[3];
    double glint_scale, glint_width, glint_fade, glint_limit;
    int32_t kind, azimuthal;
    double kk_diffuse[3], kk_specular[3], kk_exponent;
} params_1_1;
typedef struct params_1_2 {
    size_t size;
    double eta, sigma_a[3], eccentricity, alpha[3], beta[3];
    double glint_scale, glint_width, glint_fade, glint_limit;
    int32_t kind, azimuthal;
    double kk_diffuse[3], kk_specular[3], kk_exponent;
    uint32_t features;
} params_1_2;
typedef struct params_1_3 {
    size_t size;
    double eta, sigma_a[3], eccentricity, alpha[3], beta[3];
    double glint_scale, glint_width, glint_fade, glint_limit;
    int32_t kind, azimuthal;
    double kk_diffuse[3], kk_specular[3], kk_exponent;
    uint32_t features;
    int32_t longitudinal, glint_mode;
} params_1_3;
/* The 1.2 (and 1.3) plan info and table desc, whose compilers pad their end. */
typedef struct plan_info_1_2 {
    size_t size;
    uint32_t features;
    double error_bound, omit_bound[5], cost_full, cost_plan;
    size_t memory;
    uint32_t cells;
} plan_info_1_2;
typedef struct table_desc_1_2 {
    size_t size;
    uint32_t lobes, theta_d_count, phi_count;
    double theta_d_min, theta_d_max, tolerance, floor;
    uint32_t max_count;
} table_desc_1_2;

#define FILL 0xCD
static unsigned char buf[1024], copy[1024];

/* Whether buf[from, to) all hold FILL. */
static int untouched(size_t from, size_t to)
{
    for (size_t k = from; k < to; ++k)
        if (buf[k] != FILL) return 0;
    return 1;
}

/* Where each params field ends, in struct order: a size covers a field when it
 * reaches its end. */
#define END(type, f) (offsetof(type, f) + sizeof(((type *)0)->f))
static size_t params_covered(size_t size)
{
    if (size == sizeof(params_1_2)) return MARSCHNER_PARAMS_SIZE_1_2; /* its padding holds no field */
    const size_t ends[] = {MARSCHNER_PARAMS_SIZE_1_0, END(marschner_params_t, kind),
                           END(marschner_params_t, azimuthal), END(marschner_params_t, kk_diffuse),
                           END(marschner_params_t, kk_specular), MARSCHNER_PARAMS_SIZE_1_1,
                           MARSCHNER_PARAMS_SIZE_1_2, END(marschner_params_t, longitudinal),
                           MARSCHNER_PARAMS_SIZE_1_3};
    size_t covered = 0;
    for (size_t k = 0; k < sizeof ends / sizeof ends[0]; ++k)
        if (ends[k] <= size) covered = ends[k];
    return covered;
}

static void check_documented_sizes(void)
{
    if (sizeof(size_t) == 8 && offsetof(marschner_params_t, eta) == 8) {
        /* x86-64 and aarch64: by hand from the declarations above. */
        CHECK(MARSCHNER_PARAMS_SIZE_1_0 == 128 && sizeof(params_1_0) == 128, "1.0: 128");
        CHECK(MARSCHNER_PARAMS_SIZE_1_1 == 192 && sizeof(params_1_1) == 192, "1.1: 192");
        CHECK(MARSCHNER_PARAMS_SIZE_1_2 == 196 && sizeof(params_1_2) == 200,
              "1.2: 196 declared, 200 its sizeof");
        CHECK(MARSCHNER_PARAMS_SIZE_1_3 == 204 && sizeof(params_1_3) == 208,
              "1.3: 204 declared, 208 its sizeof");
        CHECK(sizeof(marschner_params_t) == 208, "params sizeof %zu", sizeof(marschner_params_t));
        CHECK(sizeof(marschner_scene_t) == 256 && MARSCHNER_SCENE_SIZE_1_2 == 256, "scene 256");
        CHECK(MARSCHNER_PLAN_INFO_SIZE_1_2 == 92 && sizeof(plan_info_1_2) == 96 &&
                  sizeof(marschner_plan_info_t) == 96,
              "plan info 92 declared, 96 its sizeof");
        CHECK(MARSCHNER_TABLE_DESC_SIZE_1_2 == 60 && sizeof(table_desc_1_2) == 64 &&
                  sizeof(marschner_table_desc_t) == 64,
              "table desc 60 declared, 64 its sizeof");
        CHECK(sizeof(marschner_table_info_t) == 112 && MARSCHNER_TABLE_INFO_SIZE_1_2 == 112,
              "table info 112");
    }
    /* On every ABI: no tail padding left to the compiler. */
    CHECK(sizeof(marschner_params_t) == MARSCHNER_PARAMS_SIZE_1_4, "params sizeof documented");
    CHECK(sizeof(marschner_plan_info_t) == MARSCHNER_PLAN_INFO_SIZE_1_4, "plan info documented");
    CHECK(sizeof(marschner_table_desc_t) == MARSCHNER_TABLE_DESC_SIZE_1_4, "desc documented");
    CHECK(sizeof(marschner_scene_t) == MARSCHNER_SCENE_SIZE_1_2, "scene documented");
    CHECK(sizeof(marschner_table_info_t) == MARSCHNER_TABLE_INFO_SIZE_1_2, "table info documented");
    /* The released structs are prefixes of this one. */
    CHECK(offsetof(marschner_params_t, features) == offsetof(params_1_2, features) &&
              offsetof(marschner_params_t, glint_mode) == offsetof(params_1_3, glint_mode),
          "params fields where their releases put them");
    CHECK(offsetof(marschner_plan_info_t, cells) == offsetof(plan_info_1_2, cells) &&
              offsetof(marschner_table_desc_t, max_count) == offsetof(table_desc_1_2, max_count),
          "info and desc fields where 1.2 put them");
}

/* A caller's params of `size` bytes with every byte it covers set away from the
 * defaults (kind Kajiya-Kay, exact mode, RESIDUAL, d'Eon, CONSERVE) and garbage
 * past them: the model must hold the covered fields and the defaults beyond. */
static void check_params_size(const char *release, size_t size)
{
    size_t covered = params_covered(size);
    memset(buf, FILL, sizeof buf);
    CHECK(marschner_params_init((marschner_params_t *)(void *)buf, size) == MARSCHNER_SUCCESS,
          "%s (%zu): init", release, size);
    CHECK(untouched(covered, sizeof buf), "%s (%zu): init wrote past the %zu bytes of fields",
          release, size, covered);
    marschner_params_t defaults;
    MARSCHNER_PARAMS_INIT(&defaults);
    CHECK(!memcmp(buf + sizeof(size_t), (char *)&defaults + sizeof(size_t), covered - sizeof(size_t)),
          "%s (%zu): init wrote the defaults", release, size);

    marschner_params_t given;
    memcpy(&given, buf, sizeof given);
    given.eta = 1.6;
    if (covered >= END(marschner_params_t, kind)) given.kind = MARSCHNER_KIND_KAJIYA_KAY;
    if (covered >= END(marschner_params_t, azimuthal)) given.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
    if (covered >= END(marschner_params_t, kk_exponent)) given.kk_exponent = 12.0;
    if (covered >= END(marschner_params_t, features))
        given.features = covered >= MARSCHNER_PARAMS_SIZE_1_3 ? MARSCHNER_FEATURE_ALL_1_3
                                                              : MARSCHNER_FEATURE_R;
    if (covered >= END(marschner_params_t, longitudinal))
        given.longitudinal = MARSCHNER_LONGITUDINAL_DEON;
    if (covered >= MARSCHNER_PARAMS_SIZE_1_3) given.glint_mode = MARSCHNER_GLINT_CONSERVE;
    /* Past the covered fields: bytes no valid field holds (an enum of 0x5a5a5a5a). */
    memset((char *)&given + covered, 0x5a, sizeof given - covered);
    marschner_model_t *m = NULL;
    marschner_result_t rc = marschner_model_create(&given, &m);
    CHECK(rc == MARSCHNER_SUCCESS, "%s (%zu): create %s", release, size, marschner_result_name(rc));
    if (!m) return;
    marschner_params_t got;
    got.size = sizeof got;
    CHECK(marschner_model_get_params(m, &got) == MARSCHNER_SUCCESS, "get_params");
    marschner_params_t want = defaults;
    memcpy(&want, &given, covered);
    want.size = sizeof want;
    CHECK(!memcmp(&got, &want, MARSCHNER_PARAMS_SIZE_1_3),
          "%s (%zu): the model holds the %zu bytes given and the defaults", release, size, covered);
    CHECK(got.eta == 1.6 && (covered < END(marschner_params_t, kind) ? got.kind == 0 : got.kind == 1),
          "%s (%zu): eta and kind as given", release, size);

    /* get_params at that size writes what it covers, not a byte more. */
    memset(buf, FILL, sizeof buf);
    ((marschner_params_t *)(void *)buf)->size = size;
    CHECK(marschner_model_get_params(m, (marschner_params_t *)(void *)buf) == MARSCHNER_SUCCESS &&
              ((marschner_params_t *)(void *)buf)->size == size,
          "%s (%zu): get_params", release, size);
    CHECK(!memcmp(buf + sizeof(size_t), (char *)&want + sizeof(size_t), covered - sizeof(size_t)) &&
              untouched(covered, sizeof buf),
          "%s (%zu): get_params wrote exactly the %zu bytes of fields", release, size, covered);
    marschner_model_destroy(m);
}

static void check_params_refused(size_t size)
{
    memset(buf, FILL, sizeof buf);
    CHECK(marschner_params_init((marschner_params_t *)(void *)buf, size) == MARSCHNER_ERROR_STRUCT_SIZE &&
              untouched(0, sizeof buf),
          "params size %zu refused untouched", size);
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.size = size;
    marschner_model_t *m = NULL;
    CHECK(marschner_model_create(&p, &m) == MARSCHNER_ERROR_STRUCT_SIZE && !m,
          "create with size %zu refused", size);
}

/* features = 63 (every 1.3 bit) in a struct of each size: a 1.2 struct knows the
 * 1.2 bits alone, as the 1.2 library did; a 1.3 struct gets the residual lobe. */
static void check_features_by_release(void)
{
    const size_t sizes_1_2[] = {MARSCHNER_PARAMS_SIZE_1_2, sizeof(params_1_2)};
    const size_t sizes_1_3[] = {MARSCHNER_PARAMS_SIZE_1_3, sizeof(params_1_3)};
    for (int k = 0; k < 2; ++k) {
        marschner_params_t p;
        MARSCHNER_PARAMS_INIT(&p);
        p.size = sizes_1_2[k];
        marschner_model_t *m = NULL;
        p.features = MARSCHNER_FEATURE_ALL_1_3;
        CHECK(marschner_model_create(&p, &m) == MARSCHNER_ERROR_INVALID_FEATURES && !m,
              "1.2 size %zu, features 63: INVALID_FEATURES", p.size);
        p.features = MARSCHNER_FEATURE_RESIDUAL;
        CHECK(marschner_params_validate(&p) == MARSCHNER_ERROR_INVALID_FEATURES,
              "1.2 size %zu, RESIDUAL alone: INVALID_FEATURES", p.size);
        p.features = MARSCHNER_FEATURE_ALL;
        CHECK(marschner_params_validate(&p) == MARSCHNER_SUCCESS, "1.2 size %zu, features 31", p.size);
    }
    /* The 1.3 struct's RESIDUAL is on: TRT's share grows by the residual's. */
    double plain[9], with_residual[9], rgb[3];
    for (int k = 0; k < 2; ++k) {
        marschner_params_t p;
        MARSCHNER_PARAMS_INIT(&p);
        p.size = sizes_1_3[k];
        p.features = MARSCHNER_FEATURE_ALL_1_3;
        marschner_model_t *m = NULL, *m0 = NULL;
        CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "1.3 size %zu, features 63", p.size);
        p.features = MARSCHNER_FEATURE_ALL;
        CHECK(marschner_model_create(&p, &m0) == MARSCHNER_SUCCESS, "1.3 size %zu, features 31", p.size);
        if (!m || !m0) continue;
        marschner_eval_angles(m, 0.2, 0.0, -0.3, 1.0, rgb, with_residual);
        marschner_eval_angles(m0, 0.2, 0.0, -0.3, 1.0, rgb, plain);
        CHECK(with_residual[3 * MARSCHNER_LOBE_TRT] > plain[3 * MARSCHNER_LOBE_TRT] &&
                  with_residual[0] == plain[0],
              "1.3 size %zu: the residual lobe adds to TRT alone", p.size);
        marschner_model_destroy(m);
        marschner_model_destroy(m0);
    }
}

static void check_scene(void)
{
    /* One released size (1.2 = 1.3 = this one). */
    memset(buf, FILL, sizeof buf);
    CHECK(marschner_scene_init((marschner_scene_t *)(void *)buf, MARSCHNER_SCENE_SIZE_1_2) ==
                  MARSCHNER_SUCCESS &&
              untouched(MARSCHNER_SCENE_SIZE_1_2, sizeof buf),
          "scene 1.2 init");
    marschner_plan_t *plan = NULL;
    CHECK(marschner_plan_create((marschner_scene_t *)(void *)buf, &plan) == MARSCHNER_SUCCESS,
          "plan of a 1.2 scene");
    const size_t bad[] = {0, MARSCHNER_SCENE_SIZE_1_2 - 1, MARSCHNER_SCENE_SIZE_1_2 + 1, SIZE_MAX};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        memset(buf, FILL, sizeof buf);
        CHECK(marschner_scene_init((marschner_scene_t *)(void *)buf, bad[k]) ==
                      MARSCHNER_ERROR_STRUCT_SIZE &&
                  untouched(0, sizeof buf),
              "scene size %zu refused", bad[k]);
        marschner_scene_t s;
        MARSCHNER_SCENE_INIT(&s);
        s.size = bad[k];
        marschner_plan_t *other = NULL;
        CHECK(marschner_plan_create(&s, &other) == MARSCHNER_ERROR_STRUCT_SIZE && !other,
              "plan of a scene of size %zu refused", bad[k]);
    }

    /* The info at the 1.2 fields' size and at its sizeof: the same fields. */
    marschner_plan_info_t full;
    full.size = sizeof full;
    CHECK(plan && marschner_plan_get_info(plan, &full) == MARSCHNER_SUCCESS, "plan info");
    const size_t sizes[] = {MARSCHNER_PLAN_INFO_SIZE_1_2, sizeof(plan_info_1_2)};
    for (int k = 0; k < 2; ++k) {
        memset(buf, FILL, sizeof buf);
        ((marschner_plan_info_t *)(void *)buf)->size = sizes[k];
        CHECK(plan && marschner_plan_get_info(plan, (marschner_plan_info_t *)(void *)buf) ==
                          MARSCHNER_SUCCESS,
              "plan info of size %zu", sizes[k]);
        CHECK(!memcmp(buf + sizeof(size_t), (char *)&full + sizeof(size_t),
                      MARSCHNER_PLAN_INFO_SIZE_1_2 - sizeof(size_t)) &&
                  untouched(MARSCHNER_PLAN_INFO_SIZE_1_2, sizeof buf),
              "plan info of size %zu: the 1.2 fields, nothing past them", sizes[k]);
    }
    /* 1.3 accepted any size from 8 and wrote part of a field. */
    const size_t bad_info[] = {8, 50, MARSCHNER_PLAN_INFO_SIZE_1_2 - 1, sizeof full + 1};
    for (size_t k = 0; k < sizeof bad_info / sizeof bad_info[0]; ++k) {
        memset(buf, FILL, sizeof buf);
        ((marschner_plan_info_t *)(void *)buf)->size = bad_info[k];
        memcpy(copy, buf, sizeof buf);
        CHECK(plan && marschner_plan_get_info(plan, (marschner_plan_info_t *)(void *)buf) ==
                          MARSCHNER_ERROR_STRUCT_SIZE &&
                  !memcmp(buf, copy, sizeof buf),
              "plan info size %zu refused untouched", bad_info[k]);
    }
    marschner_plan_destroy(plan);
}

static void check_table(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    marschner_model_t *m = NULL;
    CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "model");
    /* The desc at the 1.2 fields' size (1.3 refused all but its sizeof) and at the
     * 1.2 sizeof; a coarse fixed grid, to be quick. */
    const size_t sizes[] = {MARSCHNER_TABLE_DESC_SIZE_1_2, sizeof(table_desc_1_2)};
    marschner_table_t *table[2] = {NULL, NULL};
    for (int k = 0; k < 2; ++k) {
        memset(buf, FILL, sizeof buf);
        marschner_table_desc_t *d = (marschner_table_desc_t *)(void *)buf;
        CHECK(marschner_table_desc_init(d, sizes[k]) == MARSCHNER_SUCCESS &&
                  untouched(MARSCHNER_TABLE_DESC_SIZE_1_2, sizeof buf),
              "desc init of size %zu writes the 1.2 fields alone", sizes[k]);
        CHECK(d->max_count == 4097 && d->tolerance == 1e-3, "desc defaults");
        d->theta_d_count = 9;
        d->phi_count = 17;
        marschner_result_t rc = marschner_table_create(m, d, &table[k]);
        CHECK(rc == MARSCHNER_SUCCESS, "table of a desc of size %zu: %s", sizes[k],
              marschner_result_name(rc));
    }
    if (table[0] && table[1]) {
        marschner_table_info_t a, b;
        a.size = b.size = MARSCHNER_TABLE_INFO_SIZE_1_2;
        marschner_table_get_info(table[0], &a);
        marschner_table_get_info(table[1], &b);
        CHECK(!memcmp(&a, &b, sizeof a) && a.theta_d_count[0] == 9 && a.phi_count[0] == 17,
              "both sizes make the same table");
    }
    const size_t bad[] = {0, 8, MARSCHNER_TABLE_DESC_SIZE_1_2 - 1, sizeof(marschner_table_desc_t) + 1};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        memset(buf, FILL, sizeof buf);
        CHECK(marschner_table_desc_init((marschner_table_desc_t *)(void *)buf, bad[k]) ==
                      MARSCHNER_ERROR_STRUCT_SIZE &&
                  untouched(0, sizeof buf),
              "desc size %zu refused untouched", bad[k]);
        marschner_table_desc_t d;
        MARSCHNER_TABLE_DESC_INIT(&d);
        d.size = bad[k];
        marschner_table_t *t = NULL;
        CHECK(marschner_table_create(m, &d, &t) == MARSCHNER_ERROR_STRUCT_SIZE && !t,
              "table of a desc of size %zu refused", bad[k]);
    }
    /* The info: one released size; 1.3 accepted any size from 8. */
    const size_t bad_info[] = {8, 40, MARSCHNER_TABLE_INFO_SIZE_1_2 - 1, MARSCHNER_TABLE_INFO_SIZE_1_2 + 1};
    for (size_t k = 0; table[0] && k < sizeof bad_info / sizeof bad_info[0]; ++k) {
        memset(buf, FILL, sizeof buf);
        ((marschner_table_info_t *)(void *)buf)->size = bad_info[k];
        memcpy(copy, buf, sizeof buf);
        CHECK(marschner_table_get_info(table[0], (marschner_table_info_t *)(void *)buf) ==
                      MARSCHNER_ERROR_STRUCT_SIZE &&
                  !memcmp(buf, copy, sizeof buf),
              "table info size %zu refused untouched", bad_info[k]);
    }
    if (table[0]) {
        memset(buf, FILL, sizeof buf);
        ((marschner_table_info_t *)(void *)buf)->size = MARSCHNER_TABLE_INFO_SIZE_1_2;
        CHECK(marschner_table_get_info(table[0], (marschner_table_info_t *)(void *)buf) ==
                      MARSCHNER_SUCCESS &&
                  untouched(MARSCHNER_TABLE_INFO_SIZE_1_2, sizeof buf),
              "table info of the 1.2 size");
    }
    marschner_table_destroy(table[0]);
    marschner_table_destroy(table[1]);
    marschner_model_destroy(m);
}

int main(void)
{
    check_documented_sizes();
    /* Every released params size, declared and as its compiler's sizeof. */
    check_params_size("1.0", MARSCHNER_PARAMS_SIZE_1_0);
    check_params_size("1.0 sizeof", sizeof(params_1_0));
    check_params_size("1.1", MARSCHNER_PARAMS_SIZE_1_1);
    check_params_size("1.1 sizeof", sizeof(params_1_1));
    check_params_size("1.2", MARSCHNER_PARAMS_SIZE_1_2);
    check_params_size("1.2 sizeof", sizeof(params_1_2));
    check_params_size("1.3", MARSCHNER_PARAMS_SIZE_1_3);
    check_params_size("1.3 sizeof", sizeof(params_1_3));
    check_params_size("1.4", MARSCHNER_PARAMS_SIZE_1_4);
    /* Sizes between releases (1.3 refused them): kind cut in two, so not read;
     * features covered and longitudinal cut; longitudinal covered, glint_mode cut. */
    check_params_size("inside kind", MARSCHNER_PARAMS_SIZE_1_0 + 2);
    check_params_size("inside longitudinal", MARSCHNER_PARAMS_SIZE_1_2 + 2);
    check_params_size("inside glint_mode", MARSCHNER_PARAMS_SIZE_1_2 + 6);
    check_params_refused(0);
    check_params_refused(MARSCHNER_PARAMS_SIZE_1_0 - 1);
    check_params_refused(sizeof(marschner_params_t) + 1);
    check_params_refused(SIZE_MAX);
    check_features_by_release();
    check_scene();
    check_table();
    return check_finish("test_struct_sizes");
}
