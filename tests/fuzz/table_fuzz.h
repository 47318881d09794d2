// What the table fuzz targets share: the input written to a scratch file (the
// readers take paths), and the promises every reader makes.
#ifndef MARSCHNER_FUZZ_TABLE_H
#define MARSCHNER_FUZZ_TABLE_H

#include "table.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>
#include <vector>

namespace fuzz_table {

// Scratch files made so far, removed when the process exits.
inline std::vector<std::string> &scratch_files()
{
    static std::vector<std::string> files;
    return files;
}

inline void remove_scratch_files()
{
    for (const std::string &f : scratch_files()) std::remove(f.c_str());
}

// A file of this process's own, rewritten for every input.
inline std::string scratch_path(const char *extension)
{
    const char *dir = std::getenv("TMPDIR");
    std::string path = std::string(dir && *dir ? dir : "/tmp") + "/marschner-fuzz-" +
                       std::to_string(static_cast<long>(getpid())) + extension;
    if (scratch_files().empty()) std::atexit(remove_scratch_files);
    scratch_files().push_back(path);
    return path;
}

inline void write_bytes(const std::string &path, const uint8_t *data, size_t size)
{
    FILE *f = std::fopen(path.c_str(), "wb");
    if (!f || std::fwrite(data, 1, size, f) != size || std::fclose(f) != 0) {
        std::fprintf(stderr, "cannot write the scratch file %s\n", path.c_str());
        std::abort();
    }
}

[[noreturn]] inline void broken(const std::string &what)
{
    std::fprintf(stderr, "requirement failed: %s\n", what.c_str());
    std::abort();
}

// A table a reader returned passes the module's own validation: every angle in
// range, every value finite, every sigma finite and non-negative, keys well formed.
inline void require_valid(const marschner_tables::Table &t, const std::string &where)
{
    try {
        marschner_tables::validate(t, where);
    } catch (const marschner_tables::TableError &e) {
        broken(std::string("a table the reader accepted does not validate: ") + e.what());
    }
}

} // namespace fuzz_table

#endif
