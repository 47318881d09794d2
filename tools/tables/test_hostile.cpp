// Hostile table files: each is refused with a message naming the file and what
// is wrong, and the reader, run in a child process, peaks below 256 MB of
// resident memory (getrusage of the child). The files are built byte by byte
// here, from the OpenEXR file layout (openexr.com, "OpenEXR File Layout"), so
// that they can claim what no writer would write.
#include "table.h"
#if MARSCHNER_TABLES_HAVE_OPENEXR
#include "exr_scan.h"
#endif

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace marschner_tables;

namespace {

int failures = 0;

void check(bool ok, const std::string &what)
{
    std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
    failures += !ok;
}

constexpr long kLimitKiB = 256 * 1024;

void write_bytes(const std::string &path, const std::string &bytes)
{
    std::ofstream out(path, std::ios::binary);
    out << bytes;
}

// Reads path in a child process. Returns the child's peak resident set in KiB
// and sets `message` to the error (empty if the read succeeded).
long read_in_child(const std::string &path, std::string &message)
{
    int fd[2];
    if (pipe(fd) != 0) return -1;
    pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        std::string m;
        try {
            read_table(path);
        } catch (const std::exception &e) {
            m = e.what();
        }
        ssize_t w = write(fd[1], m.data(), m.size());
        _exit(w == static_cast<ssize_t>(m.size()) ? 0 : 3);
    }
    close(fd[1]);
    message.clear();
    char buf[4096];
    ssize_t n;
    while ((n = read(fd[0], buf, sizeof buf)) > 0) message.append(buf, static_cast<size_t>(n));
    close(fd[0]);
    int status = 0;
    struct rusage ru {};
    if (wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return -1;
    return ru.ru_maxrss;
}

// Refused, naming the file and `needle`, below the memory limit.
void expect_refused(const std::string &path, const std::string &needle)
{
    std::string message;
    long kib = read_in_child(path, message);
    check(kib > 0 && kib < kLimitKiB && message.find(path) != std::string::npos &&
              message.find(needle) != std::string::npos,
          path + ": peak " + std::to_string(kib / 1024) + " MiB (< 256), '" + message + "'");
}

#if MARSCHNER_TABLES_HAVE_OPENEXR
std::string le(uint64_t v, int n)
{
    std::string s;
    for (int k = 0; k < n; ++k) s += static_cast<char>((v >> (8 * k)) & 0xff);
    return s;
}

std::string attribute(const std::string &name, const std::string &type, const std::string &value)
{
    return name + '\0' + type + '\0' + le(value.size(), 4) + value;
}

std::string f64(double x)
{
    uint64_t v;
    std::memcpy(&v, &x, 8);
    return le(v, 8);
}

// The header of a table of w x h float pixels R, G, B under compression `comp`
// (0 none, 3 ZIP), with the axes the reader wants (phi_r along x, theta_r along y).
std::string table_header(int w, int h, int comp)
{
    std::string channels;
    for (const char *c : {"B", "G", "R"}) channels += std::string(c) + '\0' + le(2, 4) + le(0, 4) + le(1, 4) + le(1, 4);
    channels += '\0';
    std::string window = le(0, 4) + le(0, 4) + le(static_cast<uint64_t>(w - 1), 4) +
                         le(static_cast<uint64_t>(h - 1), 4);
    std::string s = le(20000630, 4) + le(2, 4);
    s += attribute("channels", "chlist", channels);
    s += attribute("compression", "compression", std::string(1, static_cast<char>(comp)));
    s += attribute("dataWindow", "box2i", window);
    s += attribute("displayWindow", "box2i", window);
    s += attribute("lineOrder", "lineOrder", std::string(1, '\0'));
    s += attribute("marschner.table", "int", le(1, 4));
    const char *axes[4] = {"phi_r", "theta_r", "phi_i", "theta_i"};
    int counts[4] = {w, h, 1, 1};
    for (int a = 0; a < 4; ++a) {
        s += attribute(std::string(axes[a]) + ".count", "int", le(static_cast<uint64_t>(counts[a]), 4));
        s += attribute(std::string(axes[a]) + ".max", "double", f64(counts[a] > 1 ? 80.0 : 0.0));
        s += attribute(std::string(axes[a]) + ".min", "double", f64(0.0));
    }
    s += attribute("pixelAspectRatio", "float", le(0x3f800000, 4));
    s += attribute("screenWindowCenter", "v2f", le(0, 8));
    s += attribute("screenWindowWidth", "float", le(0x3f800000, 4));
    return s + '\0';
}

// An offset table of `chunks` entries laid out as if each chunk held `each`
// bytes after its 8-byte header, starting right after the table.
std::string offsets(size_t header_size, uint64_t chunks, uint64_t each)
{
    std::string s;
    uint64_t at = header_size + 8 * chunks;
    for (uint64_t c = 0; c < chunks; ++c, at += 8 + each) s += le(at, 8);
    return s;
}

void hostile_exr()
{
    // 16384^2 uncompressed, a valid offset table, no pixels (132 KB).
    std::string h = table_header(16384, 16384, 0);
    write_bytes("hostile-window.exr", h + offsets(h.size(), 16384, 16384 * 12));
    expect_refused("hostile-window.exr", "data window (16384 x 16384 pixels) is larger");
    // The same claim under ZIP: 1024 chunks of 16 lines.
    h = table_header(16384, 16384, 3);
    write_bytes("hostile-window-zip.exr", h + offsets(h.size(), 1024, 100));
    expect_refused("hostile-window-zip.exr", "data window");
    // A window the pixel limit allows (512^2), its offsets pointing past the end.
    h = table_header(512, 512, 0);
    write_bytes("hostile-no-pixels.exr", h + offsets(h.size(), 512, 512 * 12));
    expect_refused("hostile-no-pixels.exr", "chunk 1 of 512 starts outside the file");
    // Chunks present but each claiming more bytes than the file has.
    h = table_header(512, 512, 0);
    {
        std::string o = offsets(h.size(), 512, 0), body;
        for (int c = 0; c < 512; ++c) body += le(static_cast<uint64_t>(c), 4) + le(512 * 12, 4);
        write_bytes("hostile-short-chunks.exr", h + o + body);
    }
    expect_refused("hostile-short-chunks.exr", "claims 6144 bytes");
    // ZIP chunks of 10 bytes each claiming 16 lines of 512 pixels (98 KB).
    h = table_header(512, 512, 3);
    {
        std::string o = offsets(h.size(), 32, 10), body;
        for (int c = 0; c < 32; ++c) body += le(static_cast<uint64_t>(16 * c), 4) + le(10, 4) + std::string(10, 'x');
        write_bytes("hostile-zip-ratio.exr", h + o + body);
    }
    expect_refused("hostile-zip-ratio.exr", "holds 10 bytes for 98304 bytes of pixels");
    // A string attribute claiming 0x7FFFFFF0 bytes (701 bytes in all).
    std::string claim = std::string("meta:note") + '\0' + "string" + '\0' + le(0x7FFFFFF0, 4);
    std::string big = table_header(4, 3, 0);
    big.insert(8, claim); // the first attribute, the rest of the header after it
    big.resize(701, 'x');
    write_bytes("hostile-attribute.exr", big);
    expect_refused("hostile-attribute.exr", "attribute 'meta:note' claims 2147483632 bytes; 672");
    // An honest small table, then every truncation of it: refused, never read.
    Table t;
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 4; ++x) {
            Sample s;
            s.theta_r = 10.0 * y;
            s.phi_r = 30.0 * x;
            s.value[0] = s.value[1] = s.value[2] = 0.1 * (x + y);
            t.samples.push_back(s);
        }
    write_table("honest.exr", t);
    std::string message;
    long kib = read_in_child("honest.exr", message);
    check(kib > 0 && message.empty(), "honest.exr reads: '" + message + "'");
    std::ifstream in("honest.exr", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    int refused = 0, total = 0;
    for (size_t n = 0; n < bytes.size(); ++n) {
        write_bytes("hostile-cut.exr", bytes.substr(0, n));
        ++total;
        try {
            read_table("hostile-cut.exr");
        } catch (const TableError &e) {
            refused += std::string(e.what()).find("hostile-cut.exr") != std::string::npos;
        }
    }
    check(refused == total, "every truncation of honest.exr (" + std::to_string(total) +
                                " lengths) refused naming the file: " + std::to_string(refused));
    // 100000 string attributes of one byte (2.5 MB): OpenEXR keeps each in a map
    // node of about 850 bytes, 85 MiB in 1.3. Refused by their count, with the
    // reader's peak within a few times the file's size of an honest read's.
    {
        std::string many = table_header(4, 3, 0);
        many.pop_back(); // the header's terminating empty name
        char key[32];
        for (int k = 0; k < 100000; ++k) {
            std::snprintf(key, sizeof key, "meta:k%06d", k);
            many += attribute(key, "string", "v");
        }
        many += '\0';
        many += offsets(many.size(), 3, 4 * 12);
        for (int y = 0; y < 3; ++y) many += le(static_cast<uint64_t>(y), 4) + le(48, 4) + std::string(48, '\0');
        write_bytes("hostile-attributes.exr", many);
        // The child's peak starts from the parent's resident set, which the reads
        // above have grown (under AddressSanitizer its quarantine keeps what they
        // freed): the honest read is measured again here, beside the hostile one.
        std::string m;
        long honest_now = read_in_child("honest.exr", m);
        long peak = read_in_child("hostile-attributes.exr", m);
        long allowed = honest_now + 4 * static_cast<long>(many.size() / 1024) + 1024;
        check(peak > 0 && peak < allowed && m.find("hostile-attributes.exr") != std::string::npos &&
                  m.find("more than " + std::to_string(kExrMaxAttributes) + " attributes") !=
                      std::string::npos,
              "hostile-attributes.exr (100000 attributes, " + std::to_string(many.size() / 1024) +
                  " KiB): peak " + std::to_string(peak / 1024) + " MiB, at most " +
                  std::to_string(allowed / 1024) + " (an honest read's " + std::to_string(honest_now / 1024) +
                  " MiB plus 4 times the file), '" + m.substr(0, 160) + "'");
        // A table with as many metadata keys as the limit allows still reads.
        Table wide = t;
        for (uint64_t k = 0; k + 40 < kExrMaxAttributes; ++k) wide.set("k" + std::to_string(k), "v");
        write_table("wide-metadata.exr", wide);
        peak = read_in_child("wide-metadata.exr", m);
        check(peak > 0 && m.empty(), "a table of " + std::to_string(wide.metadata.size()) +
                                         " metadata keys reads: peak " + std::to_string(peak / 1024) +
                                         " MiB, '" + m + "'");
    }
    // A header of one attribute and its name cut: the scan's own message.
    write_bytes("hostile-cut.exr", table_header(4, 3, 0).substr(0, 30));
    expect_refused("hostile-cut.exr", "not a readable EXR file");
}
#endif

// CSV below 1 MB built to cost the most memory per byte: 70000 rows of minimal
// samples, one line of a million digits, and a metadata value of a million bytes.
void hostile_csv()
{
    std::string rows = "theta_i,phi_i,theta_r,phi_r,R,G,B\n";
    while (rows.size() < 1000000 - 16) rows += "0,0,0,0,0,0,0\n";
    write_bytes("hostile-rows.csv", rows);
    std::string message;
    long kib = read_in_child("hostile-rows.csv", message);
    check(kib > 0 && kib < kLimitKiB && message.empty(),
          "hostile-rows.csv (71427 rows of one sample, 1 MB) read: peak " +
              std::to_string(kib / 1024) + " MiB (< 256)");
    write_bytes("hostile-line.csv", "theta_i,phi_i,theta_r,phi_r,R,G,B\n0," +
                                         std::string(999000, '1') + ",0,0,0,0,0\n");
    kib = read_in_child("hostile-line.csv", message);
    check(kib > 0 && kib < kLimitKiB, "hostile-line.csv (a 999000-digit number): peak " +
                                          std::to_string(kib / 1024) + " MiB (< 256), '" +
                                          message.substr(0, 120) + "'");
    write_bytes("hostile-meta.csv", "# note = " + std::string(999000, 'x') +
                                         "\ntheta_i,phi_i,theta_r,phi_r,R,G,B\n0,0,0,0,1,1,1\n");
    kib = read_in_child("hostile-meta.csv", message);
    check(kib > 0 && kib < kLimitKiB, "hostile-meta.csv (a 999000-byte metadata value): peak " +
                                          std::to_string(kib / 1024) + " MiB (< 256), '" +
                                          message.substr(0, 120) + "'");
}

} // namespace

int main()
{
#if MARSCHNER_TABLES_HAVE_OPENEXR
    hostile_exr();
#endif
    hostile_csv();
    std::printf("test-tables-hostile: %d failed\n", failures);
    return failures ? 1 : 0;
}
