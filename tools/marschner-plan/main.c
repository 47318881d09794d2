/* marschner-plan SCENE...: prints the plan of each scene file (docs/plan.md);
 * --verify N also samples N direction pairs per material in each scene's domain,
 * measures the plan's error against the full model and its speed-up, and fails
 * if an error exceeds the stated bound. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <marschner/marschner.h>

#include "cli.h"
#include "params_json.h"
#include "scene_file.h"
#include "share_dir.h"
#include "verify.h"

#define PI 3.14159265358979323846

static void print_features(uint32_t f)
{
    static const char *names[5] = {"R", "TT", "TRT", "glints", "eccentricity"};
    int any = 0;
    for (int b = 0; b < 5; ++b)
        if (f & (1u << b)) printf("%s%s", any++ ? " " : "", names[b]);
    if (!any) printf("(none)");
}

static void print_range(const char *label, marschner_range_t r, double scale, const char *unit)
{
    if (r.min == r.max)
        printf("  %-13s %g%s\n", label, r.min * scale, unit);
    else
        printf("  %-13s %g .. %g%s\n", label, r.min * scale, r.max * scale, unit);
}

static void print_plan(const char *name, const marschner_scene_t *s, const marschner_plan_info_t *info)
{
    static const char *names[5] = {"R", "TT", "TRT", "glints", "eccentricity"};
    double deg = 180.0 / PI;
    printf("scene %s (%s mode, tolerance %g, floor %g)\n", name,
           s->azimuthal == MARSCHNER_AZIMUTHAL_EXACT ? "exact" : "cubic", s->tolerance, s->floor);
    print_range("eta", s->eta, 1, "");
    for (int c = 0; c < 3; ++c) {
        char label[32];
        snprintf(label, sizeof label, "sigma_a[%d]", c);
        print_range(label, s->sigma_a[c], 1, "");
    }
    print_range("eccentricity", s->eccentricity, 1, "");
    print_range("alpha_R", s->alpha_r, deg, " deg");
    print_range("beta_R", s->beta_r, deg, " deg");
    print_range("glint_scale", s->glint_scale, 1, "");
    print_range("theta_i", s->theta_i, deg, " deg");
    print_range("theta_r", s->theta_r, deg, " deg");
    print_range("phi", s->phi, deg, " deg");
    printf("  keeps:        ");
    print_features(info->features);
    printf("\n  leaves out:   ");
    print_features(MARSCHNER_FEATURE_ALL & ~info->features);
    printf("\n  error bound:  %.3g (over %u cells; tolerance %g)\n", info->error_bound,
           (unsigned)info->cells, s->tolerance);
    printf("  bound if one were left out:");
    for (int b = 0; b < 5; ++b) printf(" %s %.3g%s", names[b], info->omit_bound[b], b < 4 ? "," : "\n");
    printf("  cost model:   %.0f ns full, %.0f ns planned: expected speed-up %.2f\n", info->cost_full,
           info->cost_plan, info->cost_full / info->cost_plan);
    printf("  memory:       %zu bytes beyond the full model (tables, with --verify, are apart)\n", info->memory);
}

/* A range that is the one value x. */
static marschner_range_t point(double x)
{
    marschner_range_t r = {x, x};
    return r;
}

/* The fiber of a parameter file (marschner-fit's) in place of the scene's fiber
 * ranges: its eta, sigma_a, eccentricity, alpha_R, beta_R and glint fields as
 * single values, and its azimuthal mode. */
static void scene_from_params(marschner_scene_t *s, const marschner_params_t *p)
{
    s->azimuthal = p->azimuthal;
    s->eta = point(p->eta);
    for (int c = 0; c < 3; ++c) s->sigma_a[c] = point(p->sigma_a[c]);
    s->eccentricity = point(p->eccentricity);
    s->alpha_r = point(p->alpha[MARSCHNER_LOBE_R]);
    s->beta_r = point(p->beta[MARSCHNER_LOBE_R]);
    s->glint_scale = point(p->glint_scale);
    s->glint_width = point(p->glint_width);
    s->glint_fade = point(p->glint_fade);
    s->glint_limit = point(p->glint_limit);
}

static void usage(FILE *out)
{
    fprintf(out, "usage: marschner-plan [--verify N] [--params FILE.json] SCENE...\n"
                 "  prints each scene's plan (docs/plan.md describes the file format);\n"
                 "  --verify N  also measures the plan's error and speed-up on N direction pairs per\n"
                 "              material (1 to 10000000), and fails if an error exceeds the stated bound\n"
                 "  --params F  the fiber of marschner-fit's parameter file (docs/fit.md) in place\n"
                 "              of each scene's fiber ranges; the scene keeps its directions\n"
                 "  examples/scenes/ holds three scenes\n"
                 MARSCHNER_SHARE_NOTE);
}

static int usage_error(const cli_error *e)
{
    fprintf(stderr, "marschner-plan: %s\n", e->text);
    return CLI_EXIT_USAGE;
}

int main(int argc, char **argv)
{
    long long verify = 0;
    const char *params_path = NULL;
    const char **scenes = malloc((size_t)argc * sizeof *scenes);
    int n_scenes = 0;
    cli_error e;
    if (!scenes) return CLI_EXIT_FAILURE;
    for (int k = 1; k < argc; ++k) {
        const char *a = argv[k];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            free(scenes);
            return CLI_EXIT_SUCCESS;
        }
        if (!strcmp(a, "--verify") || !strcmp(a, "--params")) {
            if (k + 1 >= argc) return free(scenes), cli_missing_value(a, &e), usage_error(&e);
            const char *v = argv[++k];
            if (!strcmp(a, "--params")) params_path = v;
            else if (!cli_count(a, v, 1, 10000000, &verify, &e)) return free(scenes), usage_error(&e);
        } else if (a[0] == '-' && a[1] != '\0') {
            cli_unknown_option(a, &e);
            return free(scenes), usage_error(&e);
        } else {
            scenes[n_scenes++] = a;
        }
    }
    if (n_scenes == 0) {
        cli_fail(&e, "no scene file given (--help lists the options)");
        return free(scenes), usage_error(&e);
    }
    marschner_params_t fitted;
    MARSCHNER_PARAMS_INIT(&fitted);
    if (params_path) {
        char error[512];
        if (!params_json_read(params_path, &fitted, error, sizeof error)) {
            fprintf(stderr, "marschner-plan: %s\n", error);
            free(scenes);
            return CLI_EXIT_FAILURE;
        }
    }
    int failed = 0;
    for (int k = 0; k < n_scenes; ++k) {
        marschner_scene_t scene;
        char name[256], error[512];
        if (scene_file_read(scenes[k], &scene, name, sizeof name, error, sizeof error)) {
            fprintf(stderr, "marschner-plan: %s\n", error);
            failed = 1;
            continue;
        }
        if (params_path) scene_from_params(&scene, &fitted);
        marschner_plan_t *plan;
        marschner_result_t rc = marschner_plan_create(&scene, &plan);
        if (rc != MARSCHNER_SUCCESS) {
            fprintf(stderr, "marschner-plan: %s: %s\n", scenes[k], marschner_result_message(rc));
            failed = 1;
            continue;
        }
        marschner_plan_info_t info;
        info.size = sizeof info;
        marschner_plan_get_info(plan, &info);
        print_plan(name, &scene, &info);
        if (verify) {
            verify_result v;
            if (verify_plan(&scene, plan, (size_t)verify, &v)) {
                failed = 1;
            } else {
                printf("  verified:     %zu evaluations over %d materials: measured error %.3g, bound %.3g "
                       "(ratio %.3g)%s\n",
                       v.evaluations, v.materials, v.max_error, info.error_bound,
                       info.error_bound > 0 ? v.max_error / info.error_bound : 0.0,
                       v.max_error <= info.error_bound ? "" : "  BOUND EXCEEDED");
                printf("  measured:     %.1f ns full, %.1f ns planned (batch, median): speed-up %.2f\n",
                       v.ns_full, v.ns_plan, v.ns_full / v.ns_plan);
                if (v.table_materials)
                    printf("  tables:       %d circular materials, up to %zu bytes, built in %.0f ms: error %.3g "
                           "against the full model, %.3g against the plan's; %.1f ns full, %.1f ns "
                           "tabulated: speed-up %.2f\n",
                           v.table_materials, v.table_memory, v.table_build_ms, v.table_error,
                           v.table_vs_plan, v.ns_table_full, v.ns_table, v.ns_table_full / v.ns_table);
                else
                    printf("  tables:       none (%s)\n", v.table_note ? v.table_note : "no material");
                if (!(v.max_error <= info.error_bound)) failed = 1;
            }
        }
        printf("\n");
        marschner_plan_destroy(plan);
    }
    free(scenes);
    return failed ? CLI_EXIT_FAILURE : CLI_EXIT_SUCCESS;
}
