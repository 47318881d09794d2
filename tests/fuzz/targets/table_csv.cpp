// Fuzz target: bytes as a CSV table file (docs/tables.md) through read_csv.
//
// Requires: the reader either throws TableError (never another exception, never
// a crash) or returns a table that validates; and that table, written with
// write_table and read back, comes back sample for sample and entry for entry.
#include "../table_fuzz.h"

#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

namespace {

bool same_samples(const marschner_tables::Table &a, const marschner_tables::Table &b)
{
    if (a.samples.size() != b.samples.size() || a.has_sigma != b.has_sigma) return false;
    for (size_t k = 0; k < a.samples.size(); ++k) {
        const marschner_tables::Sample &x = a.samples[k], &y = b.samples[k];
        if (x.theta_i != y.theta_i || x.phi_i != y.phi_i || x.theta_r != y.theta_r ||
            x.phi_r != y.phi_r)
            return false;
        for (int c = 0; c < 3; ++c)
            if (x.value[c] != y.value[c] || (a.has_sigma && x.sigma[c] != y.sigma[c]))
                return false;
    }
    return true;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const std::string in_path = fuzz_table::scratch_path(".csv");
    static const std::string out_path = fuzz_table::scratch_path("-out.csv");
    fuzz_table::write_bytes(in_path, data, size);
    marschner_tables::Table table;
    try {
        table = marschner_tables::read_csv(in_path);
    } catch (const marschner_tables::TableError &) {
        return 0; // refused, with a message: what a malformed file should get
    } catch (const std::exception &e) {
        fuzz_table::broken(std::string("read_csv threw a non-TableError: ") + e.what());
    }
    fuzz_table::require_valid(table, "fuzz input");

    try {
        marschner_tables::write_table(out_path, table);
        marschner_tables::Table back = marschner_tables::read_csv(out_path);
        if (!same_samples(table, back)) fuzz_table::broken("samples change in a CSV round trip");
        if (back.metadata != table.metadata) fuzz_table::broken("metadata change in a round trip");
    } catch (const marschner_tables::TableError &e) {
        fuzz_table::broken(std::string("a table read from CSV cannot be written back: ") +
                           e.what());
    }
    return 0;
}
