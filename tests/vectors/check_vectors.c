/* Checks libmarschner against the shared vectors of make_vectors.py (closed forms,
 * computed without the library): bcsdf.csv through marschner_eval_angles and
 * marschner_eval_dirs, validation.csv through marschner_params_validate,
 * marschner_model_create and marschner_eval_angles. The Rust consumer checks the
 * same files through the same C ABI.
 *
 * usage: check-vectors bcsdf.csv validation.csv */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <marschner/marschner.h>

#define MAX_CELLS 16
#define REL_TOL_ANGLES 1e-12 /* bcsdf.csv's stated tolerance */
#define REL_TOL_DIRS 1e-9    /* directions add the rounding of building the vectors */

static int failures;

static void fail(const char *file, int line, const char *what)
{
    printf("FAIL: %s:%d: %s\n", file, line, what);
    ++failures;
}

/* Splits a CSV line in place; returns the cell count. */
static int split(char *line, char *cells[MAX_CELLS])
{
    int n = 0;
    line[strcspn(line, "\r\n")] = '\0';
    for (char *p = line; n < MAX_CELLS;) {
        cells[n++] = p;
        char *comma = strchr(p, ',');
        if (!comma) break;
        *comma = '\0';
        p = comma + 1;
    }
    return n;
}

static int number(const char *text, double *out)
{
    char *end;
    *out = strtod(text, &end);
    return end != text && *end == '\0';
}

static int close_to(double got, double want, double rel)
{
    return fabs(got - want) <= rel * fabs(want);
}

/* Rows of data: skips comments and the column header. */
typedef struct csv {
    const char *name;
    FILE *f;
    int line;
    int header_seen;
} csv;

static int next_row(csv *c, char *buf, size_t size, char *cells[MAX_CELLS], int *n)
{
    while (fgets(buf, (int)size, c->f)) {
        ++c->line;
        if (buf[0] == '#' || buf[0] == '\n') continue;
        if (!c->header_seen) {
            c->header_seen = 1;
            continue;
        }
        *n = split(buf, cells);
        return 1;
    }
    return 0;
}

/* A direction at (theta, phi) in the frame u = x, v = y, w = z. */
static void direction(double theta, double phi, double out[3])
{
    out[0] = sin(theta);
    out[1] = cos(theta) * cos(phi);
    out[2] = cos(theta) * sin(phi);
}

static void check_bcsdf_row(const char *file, int line, char **cells)
{
    double x[13];
    for (int k = 0; k < 13; ++k)
        if (!number(cells[k + 1], &x[k])) {
            fail(file, line, "not a number");
            return;
        }
    int tt = strcmp(cells[0], "TT") == 0;
    if (!tt && strcmp(cells[0], "R") != 0) {
        fail(file, line, "lobe is neither R nor TT");
        return;
    }
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.eta = x[0];
    p.alpha[MARSCHNER_LOBE_R] = x[1];
    p.beta[MARSCHNER_LOBE_R] = x[2];
    marschner_params_tie_lobes(&p);
    for (int c = 0; c < 3; ++c) p.sigma_a[c] = x[3 + c];
    marschner_model_t *model = NULL;
    if (marschner_model_create(&p, &model) != MARSCHNER_SUCCESS) {
        fail(file, line, "marschner_model_create refused the row's parameters");
        return;
    }
    const double *want = &x[10];
    double rgb[3], lobes[9];
    if (marschner_eval_angles(model, x[6], x[7], x[8], x[9], rgb, lobes) != MARSCHNER_SUCCESS) {
        fail(file, line, "marschner_eval_angles failed");
        marschner_model_destroy(model);
        return;
    }
    const double *lobe = tt ? &lobes[3 * MARSCHNER_LOBE_TT] : &lobes[3 * MARSCHNER_LOBE_R];
    char msg[256];
    for (int c = 0; c < 3; ++c) {
        if (!close_to(lobe[c], want[c], REL_TOL_ANGLES)) {
            snprintf(msg, sizeof msg, "%s lobe channel %d: got %.17g, want %.17g", cells[0], c,
                     lobe[c], want[c]);
            fail(file, line, msg);
        }
        /* An opaque fiber: S is the R lobe alone. */
        if (!tt && !close_to(rgb[c], want[c], REL_TOL_ANGLES)) {
            snprintf(msg, sizeof msg, "S channel %d: got %.17g, want %.17g", c, rgb[c], want[c]);
            fail(file, line, msg);
        }
    }

    double wi[3], wr[3], u[3] = {1, 0, 0}, v[3] = {0, 1, 0};
    direction(x[6], x[7], wi);
    direction(x[8], x[9], wr);
    if (marschner_eval_dirs(model, wi, wr, u, v, rgb, lobes) != MARSCHNER_SUCCESS) {
        fail(file, line, "marschner_eval_dirs failed");
    } else {
        for (int c = 0; c < 3; ++c)
            if (!close_to(lobe[c], want[c], REL_TOL_DIRS)) {
                snprintf(msg, sizeof msg, "from directions, %s lobe channel %d: got %.17g, "
                         "want %.17g", cells[0], c, lobe[c], want[c]);
                fail(file, line, msg);
            }
    }
    marschner_model_destroy(model);
}

/* Sets params field `field` (or one of the four angles) to value; 0 if unknown. */
static int set_field(marschner_params_t *p, double angles[4], const char *field, double value)
{
    static const char *angle_names[4] = {"theta_i", "phi_i", "theta_r", "phi_r"};
    int k = -1;
    char name[32];
    if (sscanf(field, "%31[a-z_][%d]", name, &k) < 1) return 0;
    for (int a = 0; a < 4; ++a)
        if (!strcmp(field, angle_names[a])) return angles[a] = value, 1;
    if (!strcmp(name, "size")) return p->size = (size_t)value, 1;
    if (!strcmp(name, "eta")) return p->eta = value, 1;
    if (!strcmp(name, "eccentricity")) return p->eccentricity = value, 1;
    if (!strcmp(name, "glint_scale")) return p->glint_scale = value, 1;
    if (!strcmp(name, "glint_width")) return p->glint_width = value, 1;
    if (!strcmp(name, "glint_fade")) return p->glint_fade = value, 1;
    if (!strcmp(name, "glint_limit")) return p->glint_limit = value, 1;
    if (k < 0 || k > 2) return 0;
    if (!strcmp(name, "sigma_a")) return p->sigma_a[k] = value, 1;
    if (!strcmp(name, "alpha")) return p->alpha[k] = value, 1;
    if (!strcmp(name, "beta")) return p->beta[k] = value, 1;
    return 0;
}

static void check_validation_row(const char *file, int line, char **cells)
{
    double value, code_number;
    if (!number(cells[1], &value) || !number(cells[3], &code_number)) {
        fail(file, line, "not a number");
        return;
    }
    marschner_result_t want = (marschner_result_t)code_number;
    char msg[256];
    if (strcmp(marschner_result_name(want), cells[2]) != 0) {
        snprintf(msg, sizeof msg, "code %d is named %s, the vectors say %s", (int)want,
                 marschner_result_name(want), cells[2]);
        fail(file, line, msg);
    }
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    double angles[4] = {0.1, 0.0, -0.2, 1.0};
    if (!set_field(&p, angles, cells[0], value)) {
        fail(file, line, "unknown field");
        return;
    }
    int is_angle = strncmp(cells[0], "theta", 5) == 0 || strncmp(cells[0], "phi", 3) == 0;
    marschner_result_t got;
    if (is_angle) {
        marschner_model_t *model = NULL;
        if (marschner_model_create(&p, &model) != MARSCHNER_SUCCESS) {
            fail(file, line, "defaults refused");
            return;
        }
        double rgb[3] = {-1, -1, -1};
        got = marschner_eval_angles(model, angles[0], angles[1], angles[2], angles[3], rgb, NULL);
        if (got != MARSCHNER_SUCCESS && (rgb[0] != -1 || rgb[1] != -1 || rgb[2] != -1))
            fail(file, line, "an error wrote to rgb");
        if (got == MARSCHNER_SUCCESS && !(rgb[0] >= 0 && rgb[1] >= 0 && rgb[2] >= 0 &&
                                          isfinite(rgb[0] + rgb[1] + rgb[2])))
            fail(file, line, "success with a non-finite or negative S");
        marschner_model_destroy(model);
    } else {
        got = marschner_params_validate(&p);
        static char sentinel_storage; /* an address no model can have */
        marschner_model_t *sentinel = (marschner_model_t *)(void *)&sentinel_storage;
        marschner_model_t *model = sentinel;
        marschner_result_t created = marschner_model_create(&p, &model);
        if (created != got) {
            snprintf(msg, sizeof msg, "validate gives %d, create gives %d", (int)got,
                     (int)created);
            fail(file, line, msg);
        }
        if (created != MARSCHNER_SUCCESS && model != sentinel)
            fail(file, line, "a failed marschner_model_create wrote *out");
        if (created == MARSCHNER_SUCCESS) marschner_model_destroy(model);
    }
    if (got != want) {
        snprintf(msg, sizeof msg, "%s = %s: got %s (%d), want %s (%d)", cells[0], cells[1],
                 marschner_result_name(got), (int)got, cells[2], (int)want);
        fail(file, line, msg);
    }
}

static int run(const char *path, int columns, void (*row)(const char *, int, char **))
{
    csv c = {path, fopen(path, "r"), 0, 0};
    if (!c.f) {
        printf("FAIL: cannot open %s\n", path);
        ++failures;
        return 0;
    }
    char buf[1024], *cells[MAX_CELLS];
    int n, rows = 0;
    while (next_row(&c, buf, sizeof buf, cells, &n)) {
        if (n != columns) {
            fail(path, c.line, "wrong number of columns");
            continue;
        }
        row(path, c.line, cells);
        ++rows;
    }
    fclose(c.f);
    if (rows == 0) fail(path, c.line, "no rows");
    return rows;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: %s bcsdf.csv validation.csv\n", argv[0]);
        return 2;
    }
    int b = run(argv[1], 14, check_bcsdf_row);
    int v = run(argv[2], 4, check_validation_row);
    printf("%d BCSDF rows, %d validation rows: %d failures\n", b, v, failures);
    return failures ? 1 : 0;
}
