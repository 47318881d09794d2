// A traced fiber's table for marschner-bench, through the one table reader
// (tools/tables: CSV or OpenEXR, every sample, every check of docs/tables.md),
// and the fiber its metadata records (marschner-trace's keys).
#include "bench.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "cli.h"
#include "table.h"

namespace {

// A metadata value as `count` numbers; throws naming the key.
void metadata_numbers(const marschner_tables::Table &t, const std::string &path, const char *key,
                      int count, bool allow_inf, double *out)
{
    const std::string *value = t.find(key);
    if (!value)
        throw marschner_tables::TableError(path + ": not a marschner-trace table (no metadata '" +
                                           key + "')");
    cli_error e;
    std::string where = path + ": metadata " + key;
    if (!cli_numbers(where.c_str(), value->c_str(), count, allow_inf, out, &e))
        throw marschner_tables::TableError(e.text);
}

double *copy_out(size_t n)
{
    double *p = static_cast<double *>(std::calloc(n ? n : 1, sizeof(double)));
    if (!p) throw std::bad_alloc();
    return p;
}

} // namespace

extern "C" int bench_traced_table_read(const char *path, size_t max_bins, bench_traced_table *out,
                                       char *error, size_t error_size)
{
    std::memset(out, 0, sizeof *out);
    try {
        marschner_tables::Table t = marschner_tables::read_table(path);
        const std::string *quantity = t.find("quantity");
        if (!quantity || (*quantity != "S" && *quantity != "N"))
            throw marschner_tables::TableError(std::string(path) +
                                               ": not a marschner-trace table of S or N (metadata quantity)");
        if (!t.has_sigma)
            throw marschner_tables::TableError(std::string(path) + ": has no sigma columns (a traced table has them)");
        if (t.samples.size() > max_bins)
            throw marschner_tables::TableError(std::string(path) + ": " + std::to_string(t.samples.size()) +
                                               " bins; marschner-bench takes at most " +
                                               std::to_string(max_bins));
        out->quantity_n = *quantity == "N";
        double bins[2];
        metadata_numbers(t, path, "eta", 1, false, &out->eta);
        metadata_numbers(t, path, "sigma_a", 3, true, out->sigma_a);
        metadata_numbers(t, path, "axis_ratio", 1, false, &out->axis_ratio);
        metadata_numbers(t, path, "tilt_deg", 1, false, &out->tilt_deg);
        metadata_numbers(t, path, "roughness_deg", 1, false, &out->roughness_deg);
        metadata_numbers(t, path, "theta_bins", 1, false, &bins[0]);
        metadata_numbers(t, path, "phi_bins", 1, false, &bins[1]);
        if (!(bins[0] >= 1 && bins[1] >= 1))
            throw marschner_tables::TableError(std::string(path) + ": metadata theta_bins and phi_bins must be >= 1");
        out->theta_bins = bins[0];
        out->phi_bins = bins[1];
        size_t n = t.samples.size();
        out->theta_i = copy_out(n), out->phi_i = copy_out(n), out->theta_r = copy_out(n);
        out->phi_r = copy_out(n), out->value = copy_out(3 * n), out->sigma = copy_out(3 * n);
        for (size_t k = 0; k < n; ++k) {
            const marschner_tables::Sample &s = t.samples[k];
            out->theta_i[k] = s.theta_i, out->phi_i[k] = s.phi_i;
            out->theta_r[k] = s.theta_r, out->phi_r[k] = s.phi_r;
            for (int c = 0; c < 3; ++c) out->value[3 * k + c] = s.value[c], out->sigma[3 * k + c] = s.sigma[c];
        }
        out->bins = n;
        return 1;
    } catch (const std::exception &e) {
        bench_traced_table_free(out);
        std::snprintf(error, error_size, "%s", e.what());
        return 0;
    }
}

extern "C" void bench_traced_table_free(bench_traced_table *t)
{
    std::free(t->theta_i), std::free(t->phi_i), std::free(t->theta_r), std::free(t->phi_r);
    std::free(t->value), std::free(t->sigma);
    std::memset(t, 0, sizeof *t);
}
