/* marschner-eval: prints S and its lobes for given angles, and a sweep over phi.
 * Angles on the command line are in degrees. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <marschner/marschner.h>

#include "cli.h"
#include "params_json.h"
#include "share_dir.h"

#define DEG (3.14159265358979323846 / 180.0)

static void usage(FILE *out)
{
    fprintf(out,
            "usage: marschner-eval [options]\n"
            "Prints S = S_R + S_TT + S_TRT (RGB, 1/sr) of the Marschner hair model.\n"
            "  --theta-i DEG --phi-i DEG    direction to the light (default 20, 0)\n"
            "  --theta-r DEG --phi-r DEG    direction to the eye (default -10, 30)\n"
            "  --sweep N                    also print N points of phi_r over [-180, 180]\n"
            "                               (default 13; 0 for none)\n"
            "  --eta X  --eccentricity A  --sigma-a R,G,B\n"
            "  --alpha-r DEG --beta-r DEG   R lobe shift and width; TT and TRT tied\n"
            "  --glint-scale K --glint-width DEG --glint-fade X --glint-limit X\n"
            "  --azimuthal cubic|exact      the paper's cubic (default) or exact Snell\n"
            "  --kind marschner|kajiya-kay  the model (Kajiya-Kay with its default K_d, K_s, p)\n"
            "  --longitudinal gaussian|deon the paper's M_p (default) or d'Eon et al. 2011's\n"
            "  --glint-mode scale|conserve  the glint's height: k_G (default) or the power\n"
            "                               the caustic's suppression removes\n"
            "  --residual off|on            the p >= 3 residual lobe (default off)\n"
            "  --melanin EU,PHEO            sigma_a from eumelanin and pheomelanin\n"
            "  --params FILE.json           parameters from marschner-fit's file (docs/fit.md);\n"
            "                               flags after it change them\n"
            MARSCHNER_SHARE_NOTE);
}

static int usage_error(const cli_error *e)
{
    fprintf(stderr, "marschner-eval: %s\n", e->text);
    return CLI_EXIT_USAGE;
}

static void print_row(double phi_r_deg, const double rgb[3], const double lobes[9])
{
    printf("%8.2f  %12.6g %12.6g %12.6g | R %12.6g  TT %12.6g %12.6g %12.6g  TRT %12.6g %12.6g "
           "%12.6g\n",
           phi_r_deg, rgb[0], rgb[1], rgb[2], lobes[0], lobes[3], lobes[4], lobes[5], lobes[6],
           lobes[7], lobes[8]);
}

int main(int argc, char **argv)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    double theta_i = 20, phi_i = 0, theta_r = -10, phi_r = 30;
    int sweep = 13;
    int tie = 0;

    cli_error e;
    int from_file = 0; /* a --params file gave values the model may refuse */
    for (int k = 1; k < argc; ++k) {
        const char *flag = argv[k];
        if (!strcmp(flag, "--help") || !strcmp(flag, "-h")) {
            usage(stdout);
            return CLI_EXIT_SUCCESS;
        }
        /* The options that take one of two words: the first sets 0, the second 1. */
        static const struct { const char *flag, *words[2]; } choices[] = {
            {"--azimuthal", {"cubic", "exact"}},
            {"--kind", {"marschner", "kajiya-kay"}},
            {"--longitudinal", {"gaussian", "deon"}},
            {"--glint-mode", {"scale", "conserve"}},
            {"--residual", {"off", "on"}},
        };
        /* The options that take a number: where it goes, its range in the flag's
         * unit (lo > hi: any finite number), and the factor into library units. */
        static const struct { const char *flag; double lo, hi; int ends; const char *unit; } numbers[] = {
            {"--theta-i", -90, 90, CLI_CLOSED, "degrees"},
            {"--phi-i", 1, 0, CLI_CLOSED, "degrees"},
            {"--theta-r", -90, 90, CLI_CLOSED, "degrees"},
            {"--phi-r", 1, 0, CLI_CLOSED, "degrees"},
            {"--eta", 1, 0, CLI_CLOSED, ""},
            {"--eccentricity", 1, 0, CLI_CLOSED, ""},
            /* TT and TRT are tied to R: alpha_TRT = -3/2 alpha_R and beta_TRT = 2 beta_R
             * stay within the library's +-90 deg and [1e-8 rad, 180 deg]. */
            {"--alpha-r", -60, 60, CLI_CLOSED, "degrees"},
            {"--beta-r", 2e-8 / DEG, 90, CLI_CLOSED, "degrees"},
            {"--glint-scale", 0, 1e6, CLI_CLOSED, ""},
            {"--glint-width", 1e-8 / DEG, 180, CLI_CLOSED, "degrees"},
            {"--glint-fade", 1, 0, CLI_CLOSED, ""},
            {"--glint-limit", 1e-6, 2, CLI_CLOSED, ""},
        };
        int choice = -1, number = -1;
        for (int c = 0; c < (int)(sizeof choices / sizeof choices[0]); ++c)
            if (!strcmp(flag, choices[c].flag)) choice = c;
        for (int c = 0; c < (int)(sizeof numbers / sizeof numbers[0]); ++c)
            if (!strcmp(flag, numbers[c].flag)) number = c;
        int known = choice >= 0 || number >= 0 || !strcmp(flag, "--params") ||
                    !strcmp(flag, "--melanin") || !strcmp(flag, "--sigma-a") || !strcmp(flag, "--sweep");
        if (!known) {
            cli_unknown_option(flag, &e);
            return usage_error(&e);
        }
        if (k + 1 >= argc) {
            cli_missing_value(flag, &e);
            return usage_error(&e);
        }
        const char *val = argv[++k];
        if (!strcmp(flag, "--params")) {
            char error[512];
            if (!params_json_read(val, &p, error, sizeof error)) {
                fprintf(stderr, "marschner-eval: %s\n", error);
                return CLI_EXIT_FAILURE;
            }
            from_file = 1;
            continue;
        }
        if (choice >= 0) {
            int second;
            if (!cli_word(flag, val, choices[choice].words, 2, &second, &e)) return usage_error(&e);
            if (choice == 0) p.azimuthal = second ? MARSCHNER_AZIMUTHAL_EXACT : MARSCHNER_AZIMUTHAL_CUBIC;
            if (choice == 1) p.kind = second ? MARSCHNER_KIND_KAJIYA_KAY : MARSCHNER_KIND_MARSCHNER;
            if (choice == 2) p.longitudinal = second ? MARSCHNER_LONGITUDINAL_DEON : MARSCHNER_LONGITUDINAL_GAUSSIAN;
            if (choice == 3) p.glint_mode = second ? MARSCHNER_GLINT_CONSERVE : MARSCHNER_GLINT_SCALE;
            if (choice == 4) {
                if (second) p.features |= MARSCHNER_FEATURE_RESIDUAL;
                else p.features &= ~(uint32_t)MARSCHNER_FEATURE_RESIDUAL;
            }
            continue;
        }
        if (!strcmp(flag, "--melanin")) {
            double c[2];
            if (!cli_numbers(flag, val, 2, 0, c, &e)) return usage_error(&e);
            if (marschner_sigma_a_from_melanin(c[0], c[1], p.sigma_a) != MARSCHNER_SUCCESS) {
                cli_fail(&e, "%s: %s", flag, marschner_result_message(MARSCHNER_ERROR_INVALID_MELANIN));
                return usage_error(&e);
            }
            continue;
        }
        if (!strcmp(flag, "--sigma-a")) {
            double c[3];
            if (!cli_numbers(flag, val, 3, 1, c, &e)) return usage_error(&e);
            for (int q = 0; q < 3; ++q) {
                if (!(c[q] >= 0)) {
                    cli_fail(&e, "%s: every channel must be >= 0 (inf is opaque), got '%s'", flag, val);
                    return usage_error(&e);
                }
                p.sigma_a[q] = c[q];
            }
            continue;
        }
        if (!strcmp(flag, "--sweep")) {
            long long n;
            if (!cli_count(flag, val, 0, 100000, &n, &e)) return usage_error(&e);
            sweep = (int)n;
            continue;
        }
        double x;
        int ok = numbers[number].lo > numbers[number].hi
                     ? cli_number(flag, val, 0, &x, &e)
                     : cli_number_in(flag, val, numbers[number].lo, numbers[number].hi,
                                     (enum cli_ends)numbers[number].ends, numbers[number].unit, &x, &e);
        if (!ok) return usage_error(&e);
        if (!strcmp(flag, "--theta-i")) theta_i = x;
        else if (!strcmp(flag, "--phi-i")) phi_i = x;
        else if (!strcmp(flag, "--theta-r")) theta_r = x;
        else if (!strcmp(flag, "--phi-r")) phi_r = x;
        else if (!strcmp(flag, "--eta")) p.eta = x;
        else if (!strcmp(flag, "--eccentricity")) p.eccentricity = x;
        else if (!strcmp(flag, "--alpha-r")) p.alpha[MARSCHNER_LOBE_R] = x * DEG, tie = 1;
        else if (!strcmp(flag, "--beta-r")) p.beta[MARSCHNER_LOBE_R] = x * DEG, tie = 1;
        else if (!strcmp(flag, "--glint-scale")) p.glint_scale = x;
        else if (!strcmp(flag, "--glint-width")) p.glint_width = x * DEG;
        else if (!strcmp(flag, "--glint-fade")) p.glint_fade = x;
        else if (!strcmp(flag, "--glint-limit")) p.glint_limit = x;
    }
    if (tie) marschner_params_tie_lobes(&p);

    /* Values the library refuses: a usage error when every value came from the
     * command line (eta against the mode, say), a failure when a file gave some. */
    marschner_model_t *model = NULL;
    marschner_result_t rc = marschner_model_create(&p, &model);
    if (rc != MARSCHNER_SUCCESS) {
        fprintf(stderr, "marschner-eval: %s: %s\n", marschner_result_name(rc),
                marschner_result_message(rc));
        return from_file ? CLI_EXIT_FAILURE : CLI_EXIT_USAGE;
    }

    double rgb[3], lobes[9];
    rc = marschner_eval_angles(model, theta_i * DEG, phi_i * DEG, theta_r * DEG, phi_r * DEG,
                               rgb, lobes);
    if (rc != MARSCHNER_SUCCESS) {
        fprintf(stderr, "marschner-eval: %s: %s\n", marschner_result_name(rc),
                marschner_result_message(rc));
        marschner_model_destroy(model);
        return CLI_EXIT_FAILURE;
    }
    printf("libmarschner %s, eta %g, sigma_a (%g, %g, %g), a %g\n", marschner_version_string(),
           p.eta, p.sigma_a[0], p.sigma_a[1], p.sigma_a[2], p.eccentricity);
    printf("theta_i %g, phi_i %g, theta_r %g, phi_r %g (degrees)\n", theta_i, phi_i, theta_r,
           phi_r);
    const char *names[3] = {"R", "TT", "TRT"};
    for (int l = 0; l < 3; ++l)
        printf("S_%-3s = (%.9g, %.9g, %.9g) 1/sr\n", names[l], lobes[3 * l], lobes[3 * l + 1],
               lobes[3 * l + 2]);
    printf("S     = (%.9g, %.9g, %.9g) 1/sr\n", rgb[0], rgb[1], rgb[2]);

    int n = sweep;
    if (n > 0) {
        printf("\nphi_r sweep at theta_i %g, phi_i %g, theta_r %g:\n", theta_i, phi_i, theta_r);
        printf("   phi_r             S (R, G, B)              |    lobes\n");
        for (int k = 0; k < n; ++k) {
            double pr = n == 1 ? 0.0 : -180.0 + 360.0 * k / (n - 1);
            marschner_eval_angles(model, theta_i * DEG, phi_i * DEG, theta_r * DEG, pr * DEG, rgb,
                                  lobes);
            print_row(pr, rgb, lobes);
        }
    }
    marschner_model_destroy(model);
    return 0;
}
