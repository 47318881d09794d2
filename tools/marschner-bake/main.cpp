// marschner-bake: tables of N_p (and the M_p lookup) of one circular fiber as
// OpenEXR textures for real-time shaders (docs/tables-baked.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bake.h"
#include "cli.h"
#include "params_json.h"
#include "scene_file.h"
#include "share_dir.h"

namespace {

const double deg = 3.14159265358979323846 / 180.0;

void usage()
{
    std::fprintf(stdout,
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

// A message and the exit status it goes with (cli.h).
int fail(const std::string &message, int status)
{
    std::fprintf(stderr, "marschner-bake: %s\n", message.c_str());
    return status;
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
    namespace cli = marschner_tools;
    try {
        for (int k = 1; k < argc; ++k) {
            std::string opt = argv[k];
            if (opt == "--help" || opt == "-h") {
                usage();
                return CLI_EXIT_SUCCESS;
            }
            if (opt == "--exact") {
                p.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
                continue;
            }
            static const std::vector<std::string> with_value{
                "-o", "--eta", "--sigma-a", "--alpha-r", "--beta-r", "--glint-scale", "--glint-width",
                "--lobes", "--tolerance", "--floor", "--theta-d", "--params", "--scene"};
            if (std::find(with_value.begin(), with_value.end(), opt) == with_value.end())
                cli::unknown_option(opt);
            if (k + 1 >= argc) cli::missing_value(opt);
            const char *v = argv[++k];
            if (opt == "-o") {
                prefix = v;
            } else if (opt == "--eta") {
                p.eta = cli::number(opt, v);
            } else if (opt == "--sigma-a") {
                std::vector<double> rgb = cli::numbers(opt, v, 3, true);
                for (int c = 0; c < 3; ++c) {
                    if (!(rgb[c] >= 0.0)) throw cli::UsageError(opt + ": every channel must be >= 0, got '" + v + "'");
                    p.sigma_a[c] = rgb[c];
                }
            } else if (opt == "--alpha-r") {
                // TT and TRT tied: alpha_TRT = -3/2 alpha_R stays within +-90 deg.
                p.alpha[0] = cli::number_in(opt, v, -60.0, 60.0, CLI_CLOSED, "degrees") * deg, tie = true;
            } else if (opt == "--beta-r") {
                // beta_TT = beta_R / 2 >= 1e-8 rad and beta_TRT = 2 beta_R <= 180 deg.
                p.beta[0] = cli::number_in(opt, v, 2e-8 / deg, 90.0, CLI_CLOSED, "degrees") * deg, tie = true;
            } else if (opt == "--glint-scale") {
                p.glint_scale = cli::number_in(opt, v, 0.0, 1e6, CLI_CLOSED, "");
            } else if (opt == "--glint-width") {
                p.glint_width = cli::number_in(opt, v, 1e-8 / deg, 180.0, CLI_CLOSED, "degrees") * deg;
            } else if (opt == "--lobes") {
                static const uint32_t lobe_bits[3] = {MARSCHNER_FEATURE_R, MARSCHNER_FEATURE_TT,
                                                      MARSCHNER_FEATURE_TRT};
                unsigned named = cli::word_set(opt, v, {"R", "TT", "TRT"});
                desc.lobes = 0;
                for (int l = 0; l < 3; ++l)
                    if (named & (1u << l)) desc.lobes |= lobe_bits[l];
            } else if (opt == "--tolerance") {
                desc.tolerance = cli::number_in(opt, v, 0.0, 1.0, CLI_OPEN_LOW, "");
            } else if (opt == "--floor") {
                desc.floor = cli::number_in(opt, v, 0.0, 1.0, CLI_OPEN_HIGH, "");
            } else if (opt == "--theta-d") {
                std::string s(v);
                size_t dots = s.find("..");
                if (dots == std::string::npos)
                    throw cli::UsageError("--theta-d takes MIN..MAX in degrees, not '" + s + "'");
                double lo = cli::number_in(opt, s.substr(0, dots), 0.0, 90.0, CLI_CLOSED, "degrees");
                double hi = cli::number_in(opt, s.substr(dots + 2), 0.0, 90.0, CLI_CLOSED, "degrees");
                if (!(lo <= hi)) throw cli::UsageError("--theta-d " + s + ": min must be <= max");
                desc.theta_d_min = lo * deg;
                desc.theta_d_max = hi == 90.0 ? 0.5 * 3.14159265358979323846 : hi * deg;
            } else if (opt == "--params") {
                char error[512];
                if (!params_json_read(v, &p, error, sizeof error)) return fail(error, CLI_EXIT_FAILURE);
                inputs.push_back(v);
                tie = false; // the file's lobes as they are, unless --alpha-r or --beta-r follow
            } else if (opt == "--scene") {
                marschner_scene_t scene;
                char name[256], error[512];
                if (scene_file_read(v, &scene, name, sizeof name, error, sizeof error))
                    return fail(error, CLI_EXIT_FAILURE);
                inputs.push_back(v);
                // |theta_d| = |theta_r - theta_i| / 2 over the scene's two ranges.
                double lo = 0.5 * (scene.theta_r.min - scene.theta_i.max);
                double hi = 0.5 * (scene.theta_r.max - scene.theta_i.min);
                desc.theta_d_min = lo > 0.0 ? lo : (hi < 0.0 ? -hi : 0.0);
                desc.theta_d_max = std::fmax(std::fabs(lo), std::fabs(hi));
                desc.tolerance = scene.tolerance;
                desc.floor = scene.floor;
            }
        }
        if (prefix.empty()) throw cli::UsageError("-o PREFIX is required (--help lists the options)");
    } catch (const cli::UsageError &e) {
        return fail(e.what(), CLI_EXIT_USAGE);
    }
    if (tie) marschner_params_tie_lobes(&p);
    // Values the library refuses: a usage error when all came from the command
    // line, a failure when a file gave some.
    int refused = inputs.empty() ? CLI_EXIT_USAGE : CLI_EXIT_FAILURE;
    marschner_model_t *model;
    marschner_result_t rc = marschner_model_create(&p, &model);
    if (rc != MARSCHNER_SUCCESS) return fail(std::string("the fiber: ") + marschner_result_message(rc), refused);
    marschner_table_t *table;
    rc = marschner_table_create(model, &desc, &table);
    if (rc != MARSCHNER_SUCCESS) {
        marschner_model_destroy(model);
        return fail(std::string("the table: ") + marschner_result_message(rc), refused);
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
        status = CLI_EXIT_FAILURE;
    }
    marschner_table_destroy(table);
    marschner_model_destroy(model);
    return status;
}
