// Tests of the table reader and writer: round trips, and every kind of malformed
// input, each of which must be rejected with a message naming the file and the
// line or pixel. Runs in its build directory and writes its files there.
#include "table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#if MARSCHNER_TABLES_HAVE_OPENEXR
#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#endif

using namespace marschner_tables;

static int failures = 0;
static int checks = 0;

#define CHECK(cond)                                                              \
    do {                                                                         \
        ++checks;                                                                \
        if (!(cond)) {                                                           \
            ++failures;                                                          \
            std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
        }                                                                        \
    } while (0)

static void write_text(const std::string &path, const std::string &text)
{
    std::ofstream out(path, std::ios::binary);
    out << text;
}

static std::string read_bytes(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Expects fn to throw TableError whose message contains every one of `parts`.
static void expect_error(const char *label, const std::function<void()> &fn,
                         const std::vector<std::string> &parts)
{
    ++checks;
    try {
        fn();
        ++failures;
        std::fprintf(stderr, "%s: no error was raised\n", label);
    } catch (const TableError &e) {
        std::string msg = e.what();
        for (const auto &p : parts)
            if (msg.find(p) == std::string::npos) {
                ++failures;
                std::fprintf(stderr, "%s: message \"%s\" lacks \"%s\"\n", label, msg.c_str(),
                             p.c_str());
            }
    } catch (const std::exception &e) {
        ++failures;
        std::fprintf(stderr, "%s: wrong exception type: %s\n", label, e.what());
    }
}

static void expect_csv_error(const char *name, const std::string &text,
                             const std::vector<std::string> &parts)
{
    std::string path = std::string("bad-") + name + ".csv";
    write_text(path, text);
    std::vector<std::string> all = parts;
    all.insert(all.begin(), path);
    expect_error(name, [&] { read_table(path); }, all);
}

// A 3 x 2 x 1 x 2 grid with distinct values and sigmas.
static Table grid_table(bool sigma)
{
    Table t;
    t.set("eta", "1.55");
    t.set("sigma_a", "0.5,0.8,1.4");
    t.set("rays", "1000");
    t.has_sigma = sigma;
    int k = 0;
    for (double ti : {-30.0, 30.0})
        for (double tr : {10.0, 20.0})
            for (double pr : {-90.0, 0.0, 90.0}) {
                Sample s;
                s.theta_i = ti;
                s.phi_i = 0.0;
                s.theta_r = tr;
                s.phi_r = pr;
                for (int c = 0; c < 3; ++c) {
                    s.value[c] = 0.1 * (k + 1) + 0.01 * c + 1.0 / 3.0;
                    s.sigma[c] = sigma ? 0.001 * (k + c + 1) : 0.0;
                }
                t.samples.push_back(s);
                ++k;
            }
    return t;
}

static bool same_samples(const Table &a, const Table &b, double tol)
{
    if (a.samples.size() != b.samples.size() || a.has_sigma != b.has_sigma) return false;
    for (size_t i = 0; i < a.samples.size(); ++i) {
        const Sample &x = a.samples[i], &y = b.samples[i];
        if (x.theta_i != y.theta_i || x.phi_i != y.phi_i || x.theta_r != y.theta_r ||
            x.phi_r != y.phi_r)
            return false;
        for (int c = 0; c < 3; ++c) {
            if (std::fabs(x.value[c] - y.value[c]) > tol * std::fabs(x.value[c])) return false;
            if (a.has_sigma && std::fabs(x.sigma[c] - y.sigma[c]) > tol * std::fabs(x.sigma[c]))
                return false;
        }
    }
    return true;
}

static bool no_temporaries_left()
{
    DIR *d = opendir(".");
    if (!d) return false;
    bool clean = true;
    while (dirent *e = readdir(d))
        if (std::strstr(e->d_name, ".tmp-")) clean = false;
    closedir(d);
    return clean;
}

static void test_csv_round_trip()
{
    for (bool sigma : {false, true}) {
        Table t = grid_table(sigma);
        write_table("round.csv", t);
        Table r = read_table("round.csv");
        CHECK(same_samples(t, r, 0.0)); // 17 digits reproduce every double
        CHECK(r.metadata == t.metadata);
    }
    // A hand-written file as docs/tables.md shows it: spaces, CRLF, blank lines,
    // plain comments, columns in another order.
    write_text("hand.csv",
               "# a plain comment without a key\r\n"
               "# eta = 1.55\r\n"
               "\r\n"
               "R, G, B, theta_i, phi_i, theta_r, phi_r\r\n"
               "0.5, 0.25, 0.125, -10, 0, 10, 180\r\n"
               "\r\n");
    Table h = read_table("hand.csv");
    CHECK(h.samples.size() == 1);
    CHECK(!h.has_sigma);
    CHECK(h.samples[0].value[1] == 0.25 && h.samples[0].phi_r == 180.0 &&
          h.samples[0].theta_i == -10.0);
    CHECK(h.find("eta") && *h.find("eta") == "1.55");
    CHECK(h.metadata.size() == 1);
}

static void test_csv_malformed()
{
    const std::string head = "theta_i,phi_i,theta_r,phi_r,R,G,B\n";
    expect_csv_error("missing-column", "theta_i,phi_i,theta_r,phi_r,R,G\n0,0,0,0,1,1\n",
                     {":1:", "lacks the column 'B'"});
    expect_csv_error("unknown-column", "theta_i,phi_i,theta_r,phi_r,R,G,B,alpha\n",
                     {":1:", "unknown column 'alpha'"});
    expect_csv_error("repeated-column", "theta_i,phi_i,theta_r,phi_r,R,G,B,R\n",
                     {":1:", "column 'R' appears twice"});
    expect_csv_error("partial-sigma", "theta_i,phi_i,theta_r,phi_r,R,G,B,sigma_R\n",
                     {":1:", "some but not all"});
    expect_csv_error("not-a-number", head + "0,0,0,0,1,1,1\n0,0,0,0,1,abc,1\n",
                     {":3:", "column G", "'abc' is not a number"});
    expect_csv_error("trailing-junk", head + "0,0,0,0,1,1.5x,1\n", {":2:", "'1.5x' is not a number"});
    expect_csv_error("empty-field", head + "0,0,,0,1,1,1\n", {":2:", "column theta_r", "not a number"});
    expect_csv_error("nan", head + "0,0,0,0,nan,1,1\n", {":2:", "column R", "not a finite number"});
    expect_csv_error("infinity", head + "0,0,0,0,1,1,-inf\n", {":2:", "column B", "not a finite number"});
    expect_csv_error("overflow", head + "0,0,0,0,1e999,1,1\n", {":2:", "not a finite number"});
    expect_csv_error("hex float", head + "0,0,0,0,0x1p-3,1,1\n", {":2:", "'0x1p-3'", "decimal"});
    // A long field is cut in the message, which says how long it was.
    std::string huge(100000, '7');
    huge += "x";
    try {
        write_text("bad-huge.csv", head + "0,0,0,0," + huge + ",1,1\n");
        read_table("bad-huge.csv");
        CHECK(!"huge field: no error");
    } catch (const TableError &e) {
        std::string m = e.what();
        CHECK(m.size() < 300 && m.find("100001 characters") != std::string::npos);
    }
    // The smallest subnormal is a finite number (strtod flags its underflow).
    write_text("subnormal.csv", head + "0,0,0,0,4.9e-324,1,1\n");
    CHECK(read_table("subnormal.csv").samples.at(0).value[0] == 4.9e-324);
    expect_csv_error("too-few-fields", head + "0,0,0,0,1,1\n", {":2:", "6 fields", "names 7"});
    expect_csv_error("too-many-fields", head + "0,0,0,0,1,1,1,1\n", {":2:", "8 fields"});
    expect_csv_error("trailing-comma", head + "0,0,0,0,1,1,1,\n", {":2:", "8 fields"});
    expect_csv_error("empty-file", "", {"no header"});
    expect_csv_error("only-comments", "# eta = 1.5\n# nothing else\n", {"no header"});
    expect_csv_error("header-only", "# eta = 1.5\n" + head, {"no samples"});
    expect_csv_error("theta-range", head + "0,0,95,0,1,1,1\n", {":2:", "theta outside"});
    expect_csv_error("phi-range", head + "0,400,0,0,1,1,1\n", {":2:", "phi outside"});
    expect_csv_error("negative-sigma",
                     "theta_i,phi_i,theta_r,phi_r,R,G,B,sigma_R,sigma_G,sigma_B\n"
                     "0,0,0,0,1,1,1,0.1,-0.1,0.1\n",
                     {":2:", "sigma is negative"});
    expect_csv_error("repeated-key", "# eta = 1.5\n# eta = 1.6\n" + head, {":2:", "'eta' appears twice"});
    expect_csv_error("bad-key", "# my key = 1\n" + head, {":1:", "'my key'"});
    expect_csv_error("binary", std::string("theta_i,phi_i\0x", 15), {":1:", "NUL"});
    expect_error("missing-file", [] { read_table("no-such-file.csv"); },
                 {"no-such-file.csv", "cannot open"});
    expect_error("extension", [] { read_table("table.txt"); }, {"table.txt", ".csv or .exr"});
}

static void test_write_checks()
{
    Table good = grid_table(false);
    write_table("keep.csv", good);
    std::string before = read_bytes("keep.csv");

    Table empty;
    expect_error("write-empty", [&] { write_table("keep.csv", empty); }, {"keep.csv", "no samples"});
    Table nan_value = good;
    nan_value.samples[3].value[1] = std::nan("");
    expect_error("write-nan", [&] { write_table("keep.csv", nan_value); },
                 {"keep.csv", "sample 3", "not a finite number"});
    Table bad_theta = good;
    bad_theta.samples[0].theta_r = -91.0;
    expect_error("write-theta", [&] { write_table("keep.csv", bad_theta); }, {"sample 0", "theta"});
    Table bad_key = good;
    bad_key.set("white space", "1");
    expect_error("write-key", [&] { write_table("keep.csv", bad_key); }, {"'white space'"});
    Table bad_value = good;
    bad_value.set("note", "two\nlines");
    expect_error("write-newline", [&] { write_table("keep.csv", bad_value); },
                 {"'note'", "line feed"});
    expect_error("write-no-dir", [&] { write_table("no/such/dir/x.csv", good); },
                 {"no/such/dir/x.csv", "temporary file"});
    // A refused write leaves the old file untouched and no temporary behind.
    CHECK(read_bytes("keep.csv") == before);
    CHECK(no_temporaries_left());
}

#if MARSCHNER_TABLES_HAVE_OPENEXR
// Writes an EXR of w x h pixels with the given channels directly through
// OpenEXR, so that the reader can be shown files the writer would refuse.
static void write_raw_exr(const std::string &path, int w, int h,
                          const std::vector<std::string> &channels, float fill, bool axes,
                          Imf::PixelType type = Imf::FLOAT, int bad_x = -1, int bad_y = -1,
                          float bad = 0.0f)
{
    Imf::Header header(w, h);
    std::vector<std::vector<float>> planes(channels.size(), std::vector<float>(w * h, fill));
    std::vector<std::vector<unsigned>> uplanes(channels.size(), std::vector<unsigned>(w * h, 1));
    Imf::FrameBuffer fb;
    for (size_t c = 0; c < channels.size(); ++c) {
        header.channels().insert(channels[c], Imf::Channel(type));
        if (bad_x >= 0) planes[c][bad_y * w + bad_x] = bad;
        if (type == Imf::FLOAT)
            fb.insert(channels[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char *>(planes[c].data()),
                                              sizeof(float), sizeof(float) * w));
        else
            fb.insert(channels[c], Imf::Slice(Imf::UINT, reinterpret_cast<char *>(uplanes[c].data()),
                                              sizeof(unsigned), sizeof(unsigned) * w));
    }
    header.insert("marschner.table", Imf::IntAttribute(1));
    if (axes) {
        const char *names[4] = {"phi_r", "theta_r", "phi_i", "theta_i"};
        int counts[4] = {w, h, 1, 1};
        for (int a = 0; a < 4; ++a) {
            std::string n = names[a];
            header.insert(n + ".min", Imf::DoubleAttribute(0.0));
            header.insert(n + ".max", Imf::DoubleAttribute(counts[a] > 1 ? 10.0 : 0.0));
            header.insert(n + ".count", Imf::IntAttribute(counts[a]));
        }
    }
    Imf::OutputFile out(path.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(h);
}

static void test_exr()
{
    for (bool sigma : {false, true}) {
        Table t = grid_table(sigma);
        write_table("round.exr", t);
        Table r = read_table("round.exr");
        CHECK(same_samples(t, r, 1e-7)); // values are stored as 32-bit floats
        // EXR keeps attributes sorted by name, so the order is not kept.
        auto sorted = [](std::vector<std::pair<std::string, std::string>> m) {
            std::sort(m.begin(), m.end());
            return m;
        };
        CHECK(sorted(r.metadata) == sorted(t.metadata));
    }
    // A hand-made grid read back in the order CSV would give it.
    Table g = read_table("round.exr");
    CHECK(g.samples.size() == 12 && g.samples[0].theta_i == -30.0 &&
          g.samples[0].theta_r == 10.0 && g.samples[0].phi_r == -90.0 &&
          g.samples[1].phi_r == 0.0 && g.samples[3].theta_r == 20.0);

    // Writing refuses a table that is not a full even grid.
    Table holes = grid_table(false);
    holes.samples.pop_back();
    expect_error("exr-not-full", [&] { write_table("holes.exr", holes); },
                 {"holes.exr", "full grid"});
    Table uneven = grid_table(false);
    for (auto &s : uneven.samples)
        if (s.phi_r == 90.0) s.phi_r = 100.0;
    expect_error("exr-uneven", [&] { write_table("uneven.exr", uneven); },
                 {"uneven.exr", "phi_r", "not evenly spaced"});
    Table doubled = grid_table(false);
    doubled.samples[1] = doubled.samples[0];
    doubled.samples[1].phi_r = -90.0;
    expect_error("exr-duplicate", [&] { write_table("dup.exr", doubled); }, {"dup.exr"});
    Table big = grid_table(false);
    big.samples[2].value[0] = 1e300;
    expect_error("exr-overflow", [&] { write_table("big.exr", big); }, {"32-bit float"});

    // Truncated and corrupt files.
    std::string bytes = read_bytes("round.exr");
    write_text("truncated.exr", bytes.substr(0, bytes.size() / 2));
    expect_error("exr-truncated", [] { read_table("truncated.exr"); }, {"truncated.exr"});
    write_text("header-only.exr", bytes.substr(0, 40));
    expect_error("exr-header-cut", [] { read_table("header-only.exr"); }, {"header-only.exr"});
    std::string corrupt = bytes;
    for (size_t k = corrupt.size() - 48; k < corrupt.size(); ++k) corrupt[k] = '\x5a';
    write_text("corrupt.exr", corrupt);
    expect_error("exr-corrupt", [] { read_table("corrupt.exr"); }, {"corrupt.exr"});
    write_text("text.exr", "theta_i,phi_i\n");
    expect_error("exr-not-exr", [] { read_table("text.exr"); }, {"text.exr", "not a readable EXR"});
    write_text("empty.exr", "");
    expect_error("exr-empty-file", [] { read_table("empty.exr"); }, {"empty.exr"});

    // Well-formed EXR files that are not valid tables.
    write_raw_exr("nan.exr", 4, 3, {"R", "G", "B"}, 0.5f, true, Imf::FLOAT, 2, 1, std::nanf(""));
    expect_error("exr-nan", [] { read_table("nan.exr"); },
                 {"nan.exr", "pixel (2, 1)", "not a finite number"});
    write_raw_exr("inf.exr", 4, 3, {"R", "G", "B"}, 0.5f, true, Imf::FLOAT, 3, 2, INFINITY);
    expect_error("exr-inf", [] { read_table("inf.exr"); }, {"pixel (3, 2)", "not a finite"});
    write_raw_exr("neg-sigma.exr", 4, 3, {"R", "G", "B", "sigma_R", "sigma_G", "sigma_B"}, 0.5f,
                  true, Imf::FLOAT, 1, 0, -0.25f);
    expect_error("exr-negative-sigma", [] { read_table("neg-sigma.exr"); },
                 {"pixel (1, 0)", "negative"});
    write_raw_exr("extra.exr", 4, 3, {"R", "G", "B", "A"}, 0.5f, true);
    expect_error("exr-unknown-channel", [] { read_table("extra.exr"); }, {"extra.exr", "unknown channel 'A'"});
    write_raw_exr("two.exr", 4, 3, {"R", "G"}, 0.5f, true);
    expect_error("exr-missing-channel", [] { read_table("two.exr"); }, {"two.exr", "R, G, B"});
    write_raw_exr("partial.exr", 4, 3, {"R", "G", "B", "sigma_G"}, 0.5f, true);
    expect_error("exr-partial-sigma", [] { read_table("partial.exr"); }, {"some but not all"});
    write_raw_exr("noaxes.exr", 4, 3, {"R", "G", "B"}, 0.5f, false);
    expect_error("exr-no-axes", [] { read_table("noaxes.exr"); }, {"noaxes.exr", "range of axis phi_r"});
    write_raw_exr("uint.exr", 4, 3, {"R", "G", "B"}, 0.5f, true, Imf::UINT);
    expect_error("exr-uint", [] { read_table("uint.exr"); }, {"uint.exr", "not 32-bit float"});
    {
        // Axes that disagree with the image size.
        Imf::Header header(4, 3);
        header.channels().insert("R", Imf::Channel(Imf::FLOAT));
        header.channels().insert("G", Imf::Channel(Imf::FLOAT));
        header.channels().insert("B", Imf::Channel(Imf::FLOAT));
        header.insert("marschner.table", Imf::IntAttribute(1));
        const char *names[4] = {"phi_r", "theta_r", "phi_i", "theta_i"};
        for (auto n : names) {
            header.insert(std::string(n) + ".min", Imf::DoubleAttribute(0.0));
            header.insert(std::string(n) + ".max", Imf::DoubleAttribute(10.0));
            header.insert(std::string(n) + ".count", Imf::IntAttribute(5));
        }
        std::vector<float> plane(12, 1.0f);
        Imf::FrameBuffer fb;
        for (auto c : {"R", "G", "B"})
            fb.insert(c, Imf::Slice(Imf::FLOAT, reinterpret_cast<char *>(plane.data()),
                                    sizeof(float), 4 * sizeof(float)));
        Imf::OutputFile out("size.exr", header);
        out.setFrameBuffer(fb);
        out.writePixels(3);
    }
    expect_error("exr-size", [] { read_table("size.exr"); }, {"size.exr", "4 x 3 pixels"});
    CHECK(no_temporaries_left());
}
#endif

// The one rule for metadata values (table.h): each of these is refused by the
// writer, by the CSV reader where a CSV line can carry it, and by the EXR
// reader from a string attribute written directly through OpenEXR, each time
// with a message naming the key and what is wrong. A value with a tab inside,
// or any other printable text, passes all three.
struct BadValue {
    const char *label;
    std::string value;
    const char *says;
    bool csv_line; // whether a "# key = value" line can hold it
};

static const std::vector<BadValue> &bad_values()
{
    static const std::vector<BadValue> v = {
        {"nul", std::string("1.5\0" "5", 5), "NUL", false},
        {"line-feed", "1.55\n", "line feed", false},
        {"line-feed-inside", "\n.55", "line feed", false},
        {"carriage-return", "1.5\r5", "carriage return", true},
        {"escape", "1.5\x1b[2J", "control character", true},
        {"delete", "1.5\x7f", "control character", true},
        {"leading-space", " 1.55", "space or tab", false},
        {"trailing-tab", "1.55\t", "space or tab", false},
    };
    return v;
}

static void test_metadata_values()
{
    Table good = grid_table(false);
    good.set("note", "a\ttab, commas = and # inside");
    write_table("values.csv", good);
    CHECK(read_table("values.csv").metadata == good.metadata);
    for (const BadValue &b : bad_values()) {
        CHECK(!metadata_value_problem(b.value).empty());
        Table t = grid_table(false);
        t.set("eta", b.value);
        std::string label = std::string("write-value-") + b.label;
        expect_error(label.c_str(), [&] { write_table("keep.csv", t); },
                     {"keep.csv", "metadata value of 'eta'", b.says});
        if (b.csv_line) {
            std::string name = std::string("value-") + b.label;
            expect_csv_error(name.c_str(),
                             "# eta = " + b.value + "\ntheta_i,phi_i,theta_r,phi_r,R,G,B\n0,0,0,0,1,1,1\n",
                             {":1:", "metadata value of 'eta'", b.says});
        }
    }
    CHECK(metadata_value_problem("").empty() && metadata_value_problem("1.55").empty() &&
          metadata_value_problem("a\tb").empty() && metadata_value_problem("\xc3\xa9").empty());
}

#if MARSCHNER_TABLES_HAVE_OPENEXR
// The EXR reader applies the same rule to what a string attribute holds.
static void test_exr_metadata_values()
{
    for (const BadValue &b : bad_values()) {
        std::string path = std::string("value-") + b.label + ".exr";
        {
            Imf::Header header(4, 3);
            for (auto c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
            header.insert("marschner.table", Imf::IntAttribute(1));
            const char *names[4] = {"phi_r", "theta_r", "phi_i", "theta_i"};
            int counts[4] = {4, 3, 1, 1};
            for (int a = 0; a < 4; ++a) {
                std::string n = names[a];
                header.insert(n + ".min", Imf::DoubleAttribute(0.0));
                header.insert(n + ".max", Imf::DoubleAttribute(counts[a] > 1 ? 10.0 : 0.0));
                header.insert(n + ".count", Imf::IntAttribute(counts[a]));
            }
            header.insert("meta:eta", Imf::StringAttribute(b.value));
            std::vector<float> plane(12, 1.0f);
            Imf::FrameBuffer fb;
            for (auto c : {"R", "G", "B"})
                fb.insert(c, Imf::Slice(Imf::FLOAT, reinterpret_cast<char *>(plane.data()),
                                        sizeof(float), 4 * sizeof(float)));
            Imf::OutputFile out(path.c_str(), header);
            out.setFrameBuffer(fb);
            out.writePixels(3);
        }
        std::string label = std::string("exr-value-") + b.label;
        expect_error(label.c_str(), [&] { read_table(path); },
                     {path, "metadata value of 'eta'", b.says});
    }
}
#endif

int main()
{
    test_metadata_values();
#if MARSCHNER_TABLES_HAVE_OPENEXR
    test_exr_metadata_values();
#endif
    test_csv_round_trip();
    test_csv_malformed();
    test_write_checks();
#if MARSCHNER_TABLES_HAVE_OPENEXR
    test_exr();
#else
    expect_error("exr-disabled", [] { read_table("x.exr"); }, {"x.exr", "no OpenEXR"});
#endif
    std::printf("%d checks, %d failed\n", checks, failures);
    return failures ? 1 : 0;
}
