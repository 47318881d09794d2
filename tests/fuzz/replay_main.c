/* Runs a fuzz target over files, without libFuzzer: each argument is a file or a
 * folder of files, each file one input. Linked with a target in builds whose
 * compiler has no libFuzzer, so the committed corpora run as ordinary tests. */
#define _POSIX_C_SOURCE 200809L /* opendir, stat under -std=c99 */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int run_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        printf("FAIL: cannot open %s\n", path);
        return 0;
    }
    size_t cap = 1 << 16, n = 0;
    uint8_t *buf = malloc(cap);
    for (size_t got; buf && (got = fread(buf + n, 1, cap - n, f)) > 0;) {
        n += got;
        if (n == cap) {
            uint8_t *grown = realloc(buf, cap *= 2);
            if (!grown) free(buf);
            buf = grown;
        }
    }
    fclose(f);
    if (!buf) {
        printf("FAIL: out of memory reading %s\n", path);
        return 0;
    }
    LLVMFuzzerTestOneInput(buf, n); /* aborts on a broken requirement */
    free(buf);
    return 1;
}

static int compare_names(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Runs every regular file of a folder, in name order; returns the count. */
static int run_folder(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return -1;
    char **names = NULL;
    size_t count = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (e->d_name[0] == '.') continue;
        char **grown = realloc(names, (count + 1) * sizeof *names);
        if (!grown) break;
        names = grown;
        size_t len = strlen(dir) + strlen(e->d_name) + 2;
        names[count] = malloc(len);
        if (!names[count]) break;
        snprintf(names[count++], len, "%s/%s", dir, e->d_name);
    }
    closedir(d);
    qsort(names, count, sizeof *names, compare_names);
    int ran = 0;
    for (size_t k = 0; k < count; ++k) {
        struct stat st;
        if (stat(names[k], &st) == 0 && S_ISREG(st.st_mode)) ran += run_file(names[k]);
        free(names[k]);
    }
    free(names);
    return ran;
}

int main(int argc, char **argv)
{
    int total = 0;
    for (int k = 1; k < argc; ++k) {
        int ran = run_folder(argv[k]);
        if (ran < 0) ran = run_file(argv[k]);
        if (ran == 0) {
            printf("FAIL: no input in %s\n", argv[k]);
            return 1;
        }
        total += ran;
    }
    if (total == 0) {
        fprintf(stderr, "usage: %s FILE-OR-FOLDER...\n", argv[0]);
        return 2;
    }
    printf("%d inputs ran without a broken requirement\n", total);
    return 0;
}
