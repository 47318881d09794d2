// The CSV table format (docs/tables.md): '#' lines with key = value metadata,
// one header line naming the columns, one line a sample.
#include "table.h"

#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace marschner_tables {

namespace {

enum Column {
    col_theta_i, col_phi_i, col_theta_r, col_phi_r,
    col_R, col_G, col_B, col_sigma_R, col_sigma_G, col_sigma_B,
    column_count
};

const char *const column_names[column_count] = {
    "theta_i", "phi_i", "theta_r", "phi_r", "R", "G", "B", "sigma_R", "sigma_G", "sigma_B"};

std::string trim(const std::string &s)
{
    size_t b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return "";
    size_t e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

// A field as a message shows it: quoted, and cut to 40 characters.
std::string quoted(const std::string &field)
{
    if (field.size() <= 40) return "'" + field + "'";
    return "'" + field.substr(0, 40) + "...' (" + std::to_string(field.size()) + " characters)";
}

std::vector<std::string> split_fields(const std::string &line)
{
    std::vector<std::string> out;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, ',')) out.push_back(trim(field));
    if (!line.empty() && line.back() == ',') out.push_back("");
    return out;
}

double *slot(Sample &s, int column)
{
    switch (column) {
    case col_theta_i: return &s.theta_i;
    case col_phi_i: return &s.phi_i;
    case col_theta_r: return &s.theta_r;
    case col_phi_r: return &s.phi_r;
    case col_R: case col_G: case col_B: return &s.value[column - col_R];
    default: return &s.sigma[column - col_sigma_R];
    }
}

} // namespace

Table read_csv(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) throw TableError(path + ": cannot open: " + std::strerror(errno));

    Table table;
    std::vector<int> columns; // column index of each field, from the header
    bool have_header = false;
    std::string line;
    long line_no = 0;
    auto fail = [&](const std::string &what) {
        throw TableError(path + ":" + std::to_string(line_no) + ": " + what);
    };

    while (std::getline(in, line)) {
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.find('\0') != std::string::npos) fail("contains a NUL byte (not a text file)");
        std::string t = trim(line);
        if (t.empty()) continue;
        if (t[0] == '#') {
            std::string body = trim(t.substr(1));
            auto eq = body.find('=');
            if (eq == std::string::npos) continue; // a plain comment
            std::string key = trim(body.substr(0, eq)), value = trim(body.substr(eq + 1));
            if (!metadata_key_ok(key))
                fail("metadata key '" + key + "' is not made of letters, digits and . _ - + :");
            if (table.find(key)) fail("metadata key '" + key + "' appears twice");
            // The rule the writer and the EXR reader apply (a bare CR inside a line,
            // say, is refused here as there).
            std::string problem = metadata_value_problem(value);
            if (!problem.empty()) fail("metadata value of '" + key + "' " + problem);
            table.metadata.emplace_back(key, value);
            continue;
        }
        std::vector<std::string> fields = split_fields(t);
        if (!have_header) {
            std::map<std::string, int> by_name;
            for (int c = 0; c < column_count; ++c) by_name[column_names[c]] = c;
            bool seen[column_count] = {};
            for (const std::string &f : fields) {
                auto it = by_name.find(f);
                if (it == by_name.end()) fail("unknown column " + quoted(f) + " in the header");
                if (seen[it->second]) fail("column " + quoted(f) + " appears twice in the header");
                seen[it->second] = true;
                columns.push_back(it->second);
            }
            for (int c = 0; c <= col_B; ++c)
                if (!seen[c]) fail(std::string("the header lacks the column '") + column_names[c] + "'");
            int sigmas = seen[col_sigma_R] + seen[col_sigma_G] + seen[col_sigma_B];
            if (sigmas != 0 && sigmas != 3)
                fail("the header has some but not all of sigma_R, sigma_G, sigma_B");
            table.has_sigma = sigmas == 3;
            have_header = true;
            continue;
        }
        if (fields.size() != columns.size())
            fail(std::to_string(fields.size()) + " fields where the header names " +
                 std::to_string(columns.size()));
        Sample s;
        for (size_t k = 0; k < fields.size(); ++k) {
            const std::string &f = fields[k];
            const char *name = column_names[columns[k]];
            char *end = nullptr;
            errno = 0;
            // Decimal numbers only: strtod's hex floats, inf and nan are not CSV numbers here.
            bool decimal = !f.empty() && f.find_first_not_of("+-.0123456789eE") == std::string::npos;
            double v = decimal ? std::strtod(f.c_str(), &end) : 0.0;
            if (!decimal) {
                std::string lower;
                for (char c : f) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
                size_t sign = !lower.empty() && (lower[0] == '+' || lower[0] == '-');
                std::string word = lower.substr(sign);
                if (word == "nan" || word == "inf" || word == "infinity")
                    fail(std::string("column ") + name + ": " + quoted(f) + " is not a finite number");
            }
            if (!decimal || *end != '\0')
                fail(std::string("column ") + name + ": " + quoted(f) +
                     " is not a number (decimal notation only)");
            // ERANGE also flags underflow: a subnormal such as 4.9e-324 is a finite value.
            if (!std::isfinite(v) || (errno == ERANGE && std::fabs(v) > 1.0))
                fail(std::string("column ") + name + ": " + quoted(f) + " is not a finite number");
            *slot(s, columns[k]) = v;
        }
        if (!(std::fabs(s.theta_i) <= 90.0 && std::fabs(s.theta_r) <= 90.0))
            fail("theta outside [-90, 90] degrees");
        if (!(std::fabs(s.phi_i) <= 360.0 && std::fabs(s.phi_r) <= 360.0))
            fail("phi outside [-360, 360] degrees");
        if (table.has_sigma)
            for (int c = 0; c < 3; ++c)
                if (s.sigma[c] < 0.0) fail("a sigma is negative");
        table.samples.push_back(s);
    }
    if (in.bad()) throw TableError(path + ": read error: " + std::strerror(errno));
    if (!have_header) throw TableError(path + ": no header line (the file is empty or all comments)");
    if (table.samples.empty()) throw TableError(path + ": the table has no samples");
    return table;
}

void write_csv_file(const std::string &path, const Table &table, const WriteOptions &options)
{
    FILE *f = std::fopen(path.c_str(), "wb");
    if (!f) throw TableError(path + ": cannot open for writing: " + std::strerror(errno));
    for (const auto &kv : table.metadata)
        std::fprintf(f, "# %s = %s\n", kv.first.c_str(), kv.second.c_str());
    int last = table.has_sigma ? col_sigma_B : col_B;
    for (int c = 0; c <= last; ++c) std::fprintf(f, c ? ",%s" : "%s", column_names[c]);
    std::fputc('\n', f);
    int digits = options.significant_digits;
    if (digits < 1 || digits > 17) digits = 17;
    for (const Sample &s : table.samples) {
        Sample copy = s;
        for (int c = 0; c <= last; ++c)
            std::fprintf(f, c ? ",%.*g" : "%.*g", digits, *slot(copy, c));
        std::fputc('\n', f);
    }
    bool ok = std::ferror(f) == 0;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) throw TableError(path + ": write error: " + std::strerror(errno));
}

} // namespace marschner_tables
