// marschner-bake: tables of N_p (and the M_p lookup) of one circular fiber as
// OpenEXR textures for real-time shaders (docs/tables-baked.md).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bake.h"
#include "params_json.h"
#include "scene_file.h"
#include "share_dir.h"

namespace {

const double deg = 3.14159265358979323846 / 180.0;

void usage()
{
    std::fprintf(stderr,
        "usage: marschner-bake [options] -o PREFIX\n"
        "  writes PREFIX-M.exr and PREFIX-N_R.exr, PREFIX-N_TT.exr, PREFIX-N_TRT.exr\n"
        "  --eta X             index of refraction (1.55)\n"
        "  --sigma-a R,G,B     absorption per channel, 1/radius (0.5,0.8,1.4)\n"
        "  --alpha-r DEG       R's shift (-7.5; TT and TRT tied)\n"
        "  --beta-r DEG        R's width (7.5; TT and TRT tied)\n"
        "  --glint-scale K     k_G (0.5)\n"
        "  --glint-width DEG   w_c (15)\n"
        "  --exact             exact Snell instead of the paper's cubic\n"
        "  --lobes LIST        of R, TT, TRT, comma-separated (all)\n"
        "  --tolerance T       relative error of N and of M (1e-3)\n"
        "  --floor F           relative to each lobe's largest value (1e-2)\n"
        "  --theta-d DEG..DEG  |theta_d| range, within 0..90 (0..90)\n"
        "  --params FILE.json  the fiber from marschner-fit's parameter file (docs/fit.md);\n"
        "                      options after it change it\n"
        "  --scene FILE        a scene file (docs/plan.md): its theta_i and theta_r ranges\n"
        "                      give the |theta_d| range, its tolerance and floor the table's;\n"
        "                      options after it change them\n"
        "Every baked file records the fiber's whole parameter set in meta: attributes.\n"
        MARSCHNER_SHARE_NOTE);
}

bool parse_number(const char *text, double &out)
{
    char *end;
    out = std::strtod(text, &end);
    return *text && !*end && std::isfinite(out);
}

bool parse_list(const char *text, double out[3])
{
    std::string s(text);
    size_t a = s.find(','), b = a == std::string::npos ? a : s.find(',', a + 1);
    if (b == std::string::npos || s.find(',', b + 1) != std::string::npos) return false;
    return parse_number(s.substr(0, a).c_str(), out[0]) &&
           parse_number(s.substr(a + 1, b - a - 1).c_str(), out[1]) &&
           parse_number(s.substr(b + 1).c_str(), out[2]);
}

bool parse_lobes(const char *text, uint32_t &bits)
{
    bits = 0;
    std::string s(text);
    size_t start = 0;
    while (start <= s.size()) {
        size_t end = s.find(',', start);
        std::string name = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
        if (name == "R") bits |= MARSCHNER_FEATURE_R;
        else if (name == "TT") bits |= MARSCHNER_FEATURE_TT;
        else if (name == "TRT") bits |= MARSCHNER_FEATURE_TRT;
        else return false;
        if (end == std::string::npos) break;
        start = end + 1;
    }
    return bits != 0;
}

int fail(const std::string &message)
{
    std::fprintf(stderr, "marschner-bake: %s\n", message.c_str());
    return 2;
}

} // namespace

int main(int argc, char **argv)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    marschner_table_desc_t desc;
    MARSCHNER_TABLE_DESC_INIT(&desc);
    std::string prefix;
    bool tie = true; // TT and TRT follow R unless a parameter file sets them
    std::vector<std::string> inputs; // the files read, which no output may replace
    for (int k = 1; k < argc; ++k) {
        std::string opt = argv[k];
        if (opt == "--help" || opt == "-h") {
            usage();
            return 0;
        }
        if (opt == "--exact") {
            p.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
            continue;
        }
        if (k + 1 >= argc) return fail(opt + " needs a value (--help lists the options)");
        const char *v = argv[++k];
        double x, rgb[3];
        if (opt == "-o") prefix = v;
        else if (opt == "--eta" && parse_number(v, x)) p.eta = x;
        else if (opt == "--sigma-a" && parse_list(v, rgb)) for (int c = 0; c < 3; ++c) p.sigma_a[c] = rgb[c];
        else if (opt == "--alpha-r" && parse_number(v, x)) p.alpha[0] = x * deg, tie = true;
        else if (opt == "--beta-r" && parse_number(v, x)) p.beta[0] = x * deg, tie = true;
        else if (opt == "--glint-scale" && parse_number(v, x)) p.glint_scale = x;
        else if (opt == "--glint-width" && parse_number(v, x)) p.glint_width = x * deg;
        else if (opt == "--lobes" && parse_lobes(v, desc.lobes)) {}
        else if (opt == "--tolerance" && parse_number(v, x)) desc.tolerance = x;
        else if (opt == "--floor" && parse_number(v, x)) desc.floor = x;
        else if (opt == "--theta-d") {
            std::string s(v);
            size_t dots = s.find("..");
            double lo, hi;
            if (dots == std::string::npos || !parse_number(s.substr(0, dots).c_str(), lo) ||
                !parse_number(s.substr(dots + 2).c_str(), hi))
                return fail("--theta-d takes MIN..MAX in degrees, not `" + s + "`");
            if (!(lo >= 0.0 && lo <= hi && hi <= 90.0))
                return fail("--theta-d " + s + ": the range must lie within 0..90 degrees, min <= max");
            desc.theta_d_min = lo * deg;
            desc.theta_d_max = hi == 90.0 ? 0.5 * 3.14159265358979323846 : hi * deg;
        } else if (opt == "--params") {
            char error[512];
            if (!params_json_read(v, &p, error, sizeof error)) return fail(error);
            inputs.push_back(v);
            tie = false; // the file's lobes as they are, unless --alpha-r or --beta-r follow
        } else if (opt == "--scene") {
            marschner_scene_t scene;
            char name[256], error[512];
            if (scene_file_read(v, &scene, name, sizeof name, error, sizeof error)) return fail(error);
            inputs.push_back(v);
            // |theta_d| = |theta_r - theta_i| / 2 over the scene's two ranges.
            double lo = 0.5 * (scene.theta_r.min - scene.theta_i.max);
            double hi = 0.5 * (scene.theta_r.max - scene.theta_i.min);
            desc.theta_d_min = lo > 0.0 ? lo : (hi < 0.0 ? -hi : 0.0);
            desc.theta_d_max = std::fmax(std::fabs(lo), std::fabs(hi));
            desc.tolerance = scene.tolerance;
            desc.floor = scene.floor;
        } else
            return fail(opt + ": unknown option or bad value `" + v + "` (--help lists the options)");
    }
    if (prefix.empty()) return fail("-o PREFIX is required (--help lists the options)");
    if (tie) marschner_params_tie_lobes(&p);
    marschner_model_t *model;
    marschner_result_t rc = marschner_model_create(&p, &model);
    if (rc != MARSCHNER_SUCCESS) return fail(std::string("the fiber: ") + marschner_result_message(rc));
    marschner_table_t *table;
    rc = marschner_table_create(model, &desc, &table);
    if (rc != MARSCHNER_SUCCESS) {
        marschner_model_destroy(model);
        return fail(std::string("the table: ") + marschner_result_message(rc));
    }
    int status = 0;
    try {
        std::vector<std::pair<std::string, std::string>> meta{{"source", "marschner-bake"}};
        for (const auto &kv : marschner_bake::params_metadata(p)) meta.push_back(kv);
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g", desc.tolerance);
        meta.emplace_back("tolerance", buf);
        std::snprintf(buf, sizeof buf, "%.17g", desc.floor);
        meta.emplace_back("floor", buf);
        marschner_bake::Baked baked = marschner_bake::bake(model, table, desc.tolerance, desc.floor, meta);
        marschner_bake::write_baked(prefix, baked, inputs);
        marschner_table_info_t info;
        info.size = sizeof info;
        marschner_table_get_info(table, &info);
        const char *names[3] = {"N_R", "N_TT", "N_TRT"};
        for (int l = 0; l < 3; ++l)
            if (baked.has_n[l])
                std::printf("%s: %u x %u texels (phi x theta_d), probe error %.3g\n",
                            marschner_bake::texture_path(prefix, names[l]).c_str(), info.phi_count[l],
                            info.theta_d_count[l], info.probe_error[l]);
        std::printf("%s: %d texels over theta_h\n", marschner_bake::texture_path(prefix, "M").c_str(),
                    baked.m.width);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "marschner-bake: %s\n", e.what());
        status = 1;
    }
    marschner_table_destroy(table);
    marschner_model_destroy(model);
    return status;
}
