// Table checks, format dispatch and the write-then-rename step.
#include "table.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sys/stat.h>
#include <unistd.h>

namespace marschner_tables {

void Table::set(const std::string &key, const std::string &value)
{
    for (auto &kv : metadata)
        if (kv.first == key) {
            kv.second = value;
            return;
        }
    metadata.emplace_back(key, value);
}

const std::string *Table::find(const std::string &key) const
{
    for (const auto &kv : metadata)
        if (kv.first == key) return &kv.second;
    return nullptr;
}

bool metadata_key_ok(const std::string &key)
{
    if (key.empty()) return false;
    for (char c : key) {
        bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '.' || c == '_' || c == '-' || c == '+' || c == ':';
        if (!ok) return false;
    }
    return true;
}

std::string metadata_value_problem(const std::string &value)
{
    for (size_t i = 0; i < value.size(); ++i) {
        unsigned char c = static_cast<unsigned char>(value[i]);
        if ((c >= 0x20 && c != 0x7f) || c == '\t') continue;
        const char *what = c == 0 ? "a NUL" : c == '\n' ? "a line feed"
                         : c == '\r' ? "a carriage return" : "a control character";
        char where[64];
        std::snprintf(where, sizeof where, " (byte 0x%02x) at offset %zu", c, i);
        return std::string("contains ") + what + where +
               "; a value is one line of text without control characters";
    }
    if (!value.empty() && (value.front() == ' ' || value.front() == '\t' ||
                           value.back() == ' ' || value.back() == '\t'))
        return "starts or ends with a space or tab, which a CSV file does not keep";
    return "";
}

static std::string lower_extension(const std::string &path)
{
    auto slash = path.find_last_of('/');
    auto dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot + 1);
    for (char &c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

Format format_of(const std::string &path)
{
    std::string ext = lower_extension(path);
    if (ext == "csv") return Format::csv;
    if (ext == "exr") return Format::exr;
    throw TableError(path + ": unknown table format (the name must end in .csv or .exr)");
}

bool exr_supported()
{
#if MARSCHNER_TABLES_HAVE_OPENEXR
    return true;
#else
    return false;
#endif
}

static void require_exr(const std::string &path)
{
    if (!exr_supported())
        throw TableError(path + ": this build has no OpenEXR support (meson option openexr)");
}

void validate(const Table &table, const std::string &where)
{
    if (table.samples.empty()) throw TableError(where + ": the table has no samples");
    std::set<std::string> keys;
    for (const auto &kv : table.metadata) {
        if (!metadata_key_ok(kv.first))
            throw TableError(where + ": metadata key '" + kv.first +
                             "' is not made of letters, digits and . _ - + :");
        if (!keys.insert(kv.first).second)
            throw TableError(where + ": metadata key '" + kv.first + "' appears twice");
        std::string problem = metadata_value_problem(kv.second);
        if (!problem.empty())
            throw TableError(where + ": metadata value of '" + kv.first + "' " + problem);
    }
    for (size_t i = 0; i < table.samples.size(); ++i) {
        const Sample &s = table.samples[i];
        auto fail = [&](const std::string &what) {
            throw TableError(where + ": sample " + std::to_string(i) + ": " + what);
        };
        const double thetas[2] = {s.theta_i, s.theta_r};
        const double phis[2] = {s.phi_i, s.phi_r};
        for (double t : thetas)
            if (!(std::fabs(t) <= 90.0)) fail("theta must be a number in [-90, 90] degrees");
        for (double p : phis)
            if (!(std::fabs(p) <= 360.0)) fail("phi must be a number in [-360, 360] degrees");
        for (int c = 0; c < 3; ++c) {
            if (!std::isfinite(s.value[c])) fail("a value is not a finite number");
            if (table.has_sigma && !(std::isfinite(s.sigma[c]) && s.sigma[c] >= 0.0))
                fail("a sigma is not a finite number >= 0");
        }
    }
}

Table read_table(const std::string &path)
{
    Format f = format_of(path);
    if (f == Format::exr) {
        require_exr(path);
#if MARSCHNER_TABLES_HAVE_OPENEXR
        return read_exr(path);
#endif
    }
    return read_csv(path);
}

void write_table(const std::string &path, const Table &table, const WriteOptions &options)
{
    Format f = format_of(path);
    if (f == Format::exr) require_exr(path);
    validate(table, path);

    // A temporary name in the same directory, so rename() replaces atomically.
    std::string tmpl = path + ".tmp-XXXXXX";
    std::vector<char> name(tmpl.begin(), tmpl.end());
    name.push_back('\0');
    int fd = mkstemp(name.data());
    if (fd < 0)
        throw TableError(path + ": cannot create a temporary file: " + std::strerror(errno));
    // mkstemp makes the file private; give it the mode a plain create would.
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    close(fd);
    std::string tmp(name.data());
    try {
#if MARSCHNER_TABLES_HAVE_OPENEXR
        if (f == Format::exr)
            write_exr_file(tmp, table);
        else
#endif
            write_csv_file(tmp, table, options);
    } catch (const TableError &e) {
        std::remove(tmp.c_str());
        // The message names the temporary file; name the real one.
        std::string msg = e.what();
        if (msg.compare(0, tmp.size(), tmp) == 0) msg = path + msg.substr(tmp.size());
        throw TableError(msg);
    } catch (...) {
        std::remove(tmp.c_str());
        throw;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        int err = errno;
        std::remove(tmp.c_str());
        throw TableError(path + ": cannot rename the temporary file into place: " +
                         std::strerror(err));
    }
}

} // namespace marschner_tables
