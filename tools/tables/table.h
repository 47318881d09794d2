// Measured tables: samples of a fiber's scattering over incident and exit
// directions, with metadata. One reader and one writer for every tool; the
// formats are described in docs/tables.md.
#ifndef MARSCHNER_TABLES_TABLE_H
#define MARSCHNER_TABLES_TABLE_H

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace marschner_tables {

// One sample: directions in degrees in the fiber frame (docs/tables.md), a
// value per RGB channel and, when the table has them, its standard deviation.
struct Sample {
    double theta_i = 0.0, phi_i = 0.0, theta_r = 0.0, phi_r = 0.0;
    double value[3] = {0.0, 0.0, 0.0};
    double sigma[3] = {0.0, 0.0, 0.0};
};

struct Table {
    // key = value pairs in the order they were written; keys are unique.
    std::vector<std::pair<std::string, std::string>> metadata;
    bool has_sigma = false; // whether every sample's sigma is meaningful
    std::vector<Sample> samples;

    // Adds or replaces a key.
    void set(const std::string &key, const std::string &value);
    // The value of key, or nullptr if it is absent.
    const std::string *find(const std::string &key) const;
};

// Every failure to read or write a table: the message names the file and, when
// there is one, the line or pixel.
class TableError : public std::runtime_error {
public:
    explicit TableError(const std::string &message) : std::runtime_error(message) {}
};

enum class Format { csv, exr };

// The format an output or input path names by its extension (.csv or .exr,
// any case); throws TableError for any other.
Format format_of(const std::string &path);

// Whether this build can read and write OpenEXR tables.
bool exr_supported();

// Reads a table in the format its extension names. Throws TableError.
Table read_table(const std::string &path);

struct WriteOptions {
    int significant_digits = 17; // CSV only: 17 reproduces every double exactly
};

// Checks the table (see validate), writes it to a temporary file beside path
// and renames it over path, so a failed write never leaves a partial file.
// Throws TableError.
void write_table(const std::string &path, const Table &table,
                 const WriteOptions &options = WriteOptions());

// Throws TableError, naming `where` and the sample, if a sample's angle is out
// of range or not finite, a value or sigma is not finite, a sigma is negative,
// a metadata key is malformed or repeated, or the table is empty.
void validate(const Table &table, const std::string &where);

// The format-specific halves; read_table and write_table dispatch to them.
Table read_csv(const std::string &path);
void write_csv_file(const std::string &path, const Table &table, const WriteOptions &options);
Table read_exr(const std::string &path);
void write_exr_file(const std::string &path, const Table &table);

// Whether a metadata key is well formed: letters, digits and . _ - + :.
bool metadata_key_ok(const std::string &key);

// The one rule for metadata values, which the CSV and EXR readers and validate
// all apply: a value is one line of text that a CSV file holds unchanged, so no
// control character (a byte below 0x20 other than tab, or 0x7f: NUL, CR, LF
// among them) and no space or tab at either end (the CSV reader trims them).
// Returns "" for a good value, else what is wrong with it ("contains a line
// feed (byte 0x0a) at offset 3"), for a message that names the key.
std::string metadata_value_problem(const std::string &value);

} // namespace marschner_tables

#endif
