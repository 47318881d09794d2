// Fuzz target: bytes as an OpenEXR table file (docs/tables.md) through read_exr.
//
// Requires: the reader either throws TableError (never another exception, never
// a crash, never an allocation the file's size cannot justify) or returns a
// table that validates.
#include "../table_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const std::string path = fuzz_table::scratch_path(".exr");
    fuzz_table::write_bytes(path, data, size);
    try {
        marschner_tables::Table table = marschner_tables::read_exr(path);
        fuzz_table::require_valid(table, "fuzz input");
    } catch (const marschner_tables::TableError &) {
        return 0;
    } catch (const std::exception &e) {
        fuzz_table::broken(std::string("read_exr threw a non-TableError: ") + e.what());
    }
    return 0;
}
