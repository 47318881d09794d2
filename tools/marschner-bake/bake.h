// Baking a fiber's tables into OpenEXR textures and reading them back
// (docs/tables-baked.md gives the layout).
#ifndef MARSCHNER_BAKE_BAKE_H
#define MARSCHNER_BAKE_BAKE_H

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <marschner/marschner.h>

#include "sampler.h"

namespace marschner_bake {

class BakeError : public std::runtime_error {
public:
    explicit BakeError(const std::string &message) : std::runtime_error(message) {}
};

// One texture: texel (x, y) at x_min + (x_max - x_min) x / (width - 1), and the
// same along y (height 1: one row). Channels by name, interleaved in texels.
struct Texture {
    std::string file_key;                 // "N_R", "N_TT", "N_TRT" or "M"
    std::string x_axis, y_axis;           // "phi", "theta_d"; "theta_h", "" for M
    int width = 0, height = 0;
    double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
    std::vector<std::string> channels;    // "Y" for N_R; "R", "G", "B"; "M_R", "M_TT", "M_TRT"
    std::vector<float> texels;            // [(y * width + x) * channels + c]
    std::vector<std::pair<std::string, std::string>> metadata;

    bake_texture view() const;            // for the sampler; valid while this lives
};

struct Baked {
    bool has_n[3] = {false, false, false};
    Texture n[3];                         // by enum marschner_lobe
    Texture m;
    bake_set sampler_set(bake_texture views[4]) const; // views: storage for the four
};

// M_p(theta_h) = g(beta_p; theta_h - alpha_p) over [-pi/2, pi/2], with texel spacing
// beta_min sqrt(8 tolerance / (1 + 2 ln(1 / floor))) (docs/tables-baked.md).
Texture bake_m(const marschner_params_t &params, double tolerance, double floor);

// The table's planes as N textures, and M at the table's tolerance and floor.
Baked bake(const marschner_model_t *model, const marschner_table_t *table, double tolerance,
           double floor, const std::vector<std::pair<std::string, std::string>> &metadata);

// Every field of the fiber's parameters as metadata (name, value as text, doubles
// to 17 digits), so a baked file records the whole model it was made of.
std::vector<std::pair<std::string, std::string>> params_metadata(const marschner_params_t &params);

// The file of one texture: PREFIX-N_R.exr and so on.
std::string texture_path(const std::string &prefix, const std::string &key);

// Writes every texture to a temporary file beside its path, then renames them all
// into place (tools/common/output_files.h): all files or none. Throws BakeError
// naming the user's files; none of them may be one of the inputs (the files
// the bake read its parameters from).
void write_baked(const std::string &prefix, const Baked &baked,
                 const std::vector<std::string> &inputs = {});

// Reads PREFIX-M.exr and whichever N files exist (at least one). Throws BakeError
// naming the file and what is wrong: missing or non-float channels, axis
// attributes missing, not finite or reversed, fewer than 2 texels on an axis, a
// texel that is negative or not finite, a truncated or corrupt file.
Baked read_baked(const std::string &prefix);

} // namespace marschner_bake

#endif
