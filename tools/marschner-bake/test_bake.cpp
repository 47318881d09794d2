// Baked tables: the files hold the library's table exactly, the reference
// sampler's S from the files matches the library's table evaluation within the M
// lookup's bound and the full model within both bounds (docs/tables-baked.md),
// and malformed files are refused with a message naming the file. The reference
// values are the library's table and full evaluations; M_p's bound is checked
// against the closed-form Gaussian computed here.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <dirent.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>

#include "bake.h"

using namespace marschner_bake;

namespace {

int failures = 0, checks = 0;

void check(bool ok, const std::string &what)
{
    ++checks;
    if (!ok) {
        ++failures;
        if (failures <= 25) std::fprintf(stderr, "failed: %s\n", what.c_str());
    }
}

const double pi = 3.14159265358979323846;

unsigned long long state = 20261214ULL;
double uniform(double lo, double hi)
{
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(state >> 11) / 9007199254740992.0;
}

double gaussian(double beta, double x) { return std::exp(-x * x / (2 * beta * beta)) / (beta * std::sqrt(2 * pi)); }

void check_fiber(const char *name, marschner_params_t p, double tol, double floor)
{
    marschner_model_t *model;
    check(marschner_model_create(&p, &model) == MARSCHNER_SUCCESS, std::string(name) + ": model");
    marschner_table_desc_t desc;
    MARSCHNER_TABLE_DESC_INIT(&desc);
    desc.tolerance = tol;
    desc.floor = floor;
    desc.theta_d_max = 80 * pi / 180;
    marschner_table_t *table;
    check(marschner_table_create(model, &desc, &table) == MARSCHNER_SUCCESS, std::string(name) + ": table");
    marschner_table_info_t info;
    info.size = sizeof info;
    marschner_table_get_info(table, &info);
    std::string prefix = std::string("bake-") + name;
    for (char &c : prefix) if (c == ' ' || c == ',') c = '_';
    Baked written = bake(model, table, tol, floor, {{"source", "test-bake"}});
    write_baked(prefix, written);
    Baked b = read_baked(prefix);

    // The files hold the table's planes bit for bit.
    for (int l = 0; l < 3; ++l) {
        check(b.has_n[l], std::string(name) + ": lobe file present");
        std::vector<float> plane(b.n[l].texels.size());
        marschner_table_get(table, l, plane.data(), plane.size());
        check(plane == b.n[l].texels && b.n[l].width == static_cast<int>(info.phi_count[l]) &&
                  b.n[l].height == static_cast<int>(info.theta_d_count[l]),
              std::string(name) + ": N file equals the table's plane");
    }
    check(b.m.texels == written.m.texels, std::string(name) + ": M file round trip");

    bake_texture views[4];
    bake_set set = b.sampler_set(views);
    const int n = 20000;
    std::vector<double> ti(n), pi_(n), tr(n), pr(n), st(3 * n), lt(9 * n), sf(3 * n), lf(9 * n);
    for (int k = 0; k < n; ++k) {
        double th = uniform(-0.7, 0.7), td = uniform(-1.39, 1.39);
        ti[k] = th - td;
        tr[k] = th + td;
        if (std::fabs(ti[k]) > 0.5 * pi || std::fabs(tr[k]) > 0.5 * pi) ti[k] = -td, tr[k] = td;
        pi_[k] = uniform(-pi, pi);
        pr[k] = uniform(-3 * pi, 3 * pi);
    }
    marschner_table_eval_angles_batch(table, n, ti.data(), pi_.data(), tr.data(), pr.data(), st.data(), lt.data());
    marschner_eval_angles_batch(model, n, ti.data(), pi_.data(), tr.data(), pr.data(), sf.data(), lf.data());
    double worst_table = 0, worst_full = 0, worst_rgb = 0;
    for (int k = 0; k < n; ++k) {
        double rgb[3], lobes[9];
        bake_eval(&set, ti[k], pi_[k], tr[k], pr[k], rgb, lobes);
        double th = 0.5 * (ti[k] + tr[k]), td = 0.5 * (tr[k] - ti[k]), c2 = std::cos(td) * std::cos(td);
        double phi = std::fabs(std::remainder(pr[k] - pi_[k], 2 * pi));
        for (int l = 0; l < 3; ++l) {
            double m = gaussian(p.beta[l], th - p.alpha[l]), m0 = gaussian(p.beta[l], 0.0);
            for (int c = 0; c < 3; ++c) {
                double s_s = lobes[3 * l + c], s_t = lt[9 * k + 3 * l + c], s_f = lf[9 * k + 3 * l + c];
                double n_tab = bake_texture_sample(set.n[l], phi, std::fabs(td), l == 0 ? 0 : c);
                double n_full = m > 1e-300 ? s_f * c2 / m : 0.0;
                // The M lookup's bound alone, against the table's S.
                double bound_t = 1.05 * tol * std::fmax(m, floor * m0) * n_tab / c2 + 1e-15 * s_t;
                // Both bounds, against the full model's S: |M~N~ - MN| <= |M~ - M| N~ + M |N~ - N|.
                double bound_f = bound_t + 2.0 * tol * m * std::fmax(n_full, floor * info.node_max[l]) / c2;
                if (bound_t > 0) worst_table = std::fmax(worst_table, std::fabs(s_s - s_t) / bound_t);
                if (bound_f > 0) worst_full = std::fmax(worst_full, std::fabs(s_s - s_f) / bound_f);
                check(std::fabs(s_s - s_t) <= bound_t, std::string(name) + ": sampler against the table");
                check(m <= 1e-300 || std::fabs(s_s - s_f) <= bound_f, std::string(name) + ": sampler against the full model");
            }
        }
        for (int c = 0; c < 3; ++c)
            if (st[3 * k + c] > 0) worst_rgb = std::fmax(worst_rgb, std::fabs(rgb[c] - st[3 * k + c]) / st[3 * k + c]);
    }
    std::printf("%s: tol %g floor %g: M %d texels; sampler/table error over its bound %.3f, "
                "sampler/full %.3f; largest relative S difference to the table %.2e\n",
                name, tol, floor, b.m.width, worst_table, worst_full, worst_rgb);
    marschner_table_destroy(table);
    marschner_model_destroy(model);
}

void expect_error(const std::string &what, const std::function<void()> &f, const std::vector<std::string> &parts)
{
    try {
        f();
        check(false, what + ": no error");
    } catch (const BakeError &e) {
        std::string m = e.what();
        bool all = true;
        for (const std::string &p : parts) all &= m.find(p) != std::string::npos;
        check(all, what + ": message `" + m + "`");
    }
}

// Whether the working folder holds no temporary file of a write (NAME.tmp-XXXXXX.EXT).
bool no_temporaries()
{
    DIR *d = opendir(".");
    bool none = true;
    for (dirent *e; d && (e = readdir(d));) none &= std::string(e->d_name).find(".tmp-") == std::string::npos;
    if (d) closedir(d);
    return none;
}

void write_raw(const std::string &path, int w, int h, const std::vector<std::string> &channels, float value,
               bool format = true)
{
    Imf::Header header(w, h);
    for (const std::string &c : channels) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    if (format) header.insert("marschner.bake", Imf::IntAttribute(1));
    std::vector<float> data(static_cast<size_t>(w) * h, value);
    Imf::FrameBuffer fb;
    for (const std::string &c : channels)
        fb.insert(c, Imf::Slice(Imf::FLOAT, reinterpret_cast<char *>(data.data()), sizeof(float), sizeof(float) * w));
    Imf::OutputFile out(path.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(h);
}

std::string read_bytes(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

void check_bad_files()
{
    expect_error("missing M", [] { read_baked("bake-none"); }, {"bake-none-M.exr", "no such file"});
    // A good bake to break.
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    marschner_model_t *model;
    marschner_model_create(&p, &model);
    marschner_table_desc_t desc;
    MARSCHNER_TABLE_DESC_INIT(&desc);
    desc.theta_d_count = 5;
    desc.phi_count = 9;
    desc.lobes = MARSCHNER_FEATURE_TT;
    marschner_table_t *table;
    marschner_table_create(model, &desc, &table);
    Baked b = bake(model, table, 1e-2, 1e-2, {});
    write_baked("bake-bad", b);
    check(read_baked("bake-bad").has_n[1], "a TT-only bake reads back");
    std::string m_bytes = read_bytes("bake-bad-M.exr"), tt_bytes = read_bytes("bake-bad-N_TT.exr");
    {
        std::ofstream("bake-bad-N_TT.exr", std::ios::binary) << tt_bytes.substr(0, tt_bytes.size() / 2);
    }
    expect_error("truncated N", [] { read_baked("bake-bad"); }, {"bake-bad-N_TT.exr"});
    write_raw("bake-bad-N_TT.exr", 9, 5, {"R", "G"}, 1.0f);
    expect_error("missing channel", [] { read_baked("bake-bad"); }, {"bake-bad-N_TT.exr", "channel B"});
    write_raw("bake-bad-N_TT.exr", 9, 5, {"R", "G", "B"}, 1.0f, false);
    expect_error("not a bake", [] { read_baked("bake-bad"); }, {"bake-bad-N_TT.exr", "marschner.bake"});
    write_raw("bake-bad-N_TT.exr", 9, 5, {"R", "G", "B"}, 1.0f);
    expect_error("no axis attributes", [] { read_baked("bake-bad"); }, {"bake-bad-N_TT.exr", "x.min"});
    std::remove("bake-bad-N_TT.exr");
    expect_error("no N file", [] { read_baked("bake-bad"); }, {"no N file"});
    write_raw("bake-bad-M.exr", 40, 1, {"M_R", "M_TT", "M_TRT"}, NAN);
    // NaN texels are refused before the axis attributes would be: check either names the file.
    expect_error("NaN M", [] { read_baked("bake-bad"); }, {"bake-bad-M.exr"});
    // A failed write leaves the old files as they were and no temporary file.
    { std::ofstream("bake-bad-M.exr", std::ios::binary) << m_bytes; }
    Baked broken = b;
    broken.n[1].texels[3] = -1.0f;
    expect_error("negative texel", [&] { write_baked("bake-bad", broken); }, {"bake-bad-N_TT.exr", "negative"});
    try {
        write_baked("bake-bad", broken);
    } catch (const BakeError &e) {
        check(std::string(e.what()).find(".tmp") == std::string::npos,
              std::string("the message names the user's file: ") + e.what());
    }
    check(read_bytes("bake-bad-M.exr") == m_bytes, "failed write: old M kept");
    check(!std::ifstream("bake-bad-N_R.exr") && !std::ifstream("bake-bad-N_TRT.exr"),
          "failed write: no new N file");
    check(no_temporaries(), "failed write: no temporary file left");
    expect_error("no directory", [&] { write_baked("no-such-dir/x", b); }, {"no-such-dir/x-M.exr"});
    marschner_table_destroy(table);
    marschner_model_destroy(model);
}

} // namespace

int main()
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    try {
        check_fiber("default", p, 1e-2, 1e-2);
        check_fiber("default", p, 1e-3, 1e-2);
        marschner_params_t blond = p;
        blond.sigma_a[0] = 0.1, blond.sigma_a[1] = 0.15, blond.sigma_a[2] = 0.25;
        blond.glint_scale = 2.0;
        blond.glint_width = 10 * pi / 180;
        check_fiber("blond", blond, 1e-2, 1e-2);
        check_bad_files();
    } catch (const std::exception &e) {
        check(false, std::string("unexpected: ") + e.what());
    }
    std::printf("test-bake: %d checks, %d failed\n", checks, failures);
    return failures ? 1 : 0;
}
