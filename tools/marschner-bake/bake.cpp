// Baking (bake.h): textures from a table, OpenEXR in and out.
#include "bake.h"
#include "output_files.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImathBox.h>

#include "exr_stream.h"

namespace marschner_bake {

namespace {

const double pi = 3.14159265358979323846;
const char *const lobe_keys[3] = {"N_R", "N_TT", "N_TRT"};
const char *const format_attribute = "marschner.bake";
const std::string meta_prefix = "meta:";

std::string number(double x)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}

} // namespace

bake_texture Texture::view() const
{
    bake_texture t;
    t.width = width;
    t.height = height;
    t.channels = static_cast<int>(channels.size());
    t.x_min = x_min;
    t.x_max = x_max;
    t.y_min = y_min;
    t.y_max = y_max;
    t.texels = texels.data();
    return t;
}

bake_set Baked::sampler_set(bake_texture views[4]) const
{
    bake_set s;
    for (int p = 0; p < 3; ++p) {
        s.n[p] = nullptr;
        if (!has_n[p]) continue;
        views[p] = n[p].view();
        s.n[p] = &views[p];
    }
    views[3] = m.view();
    s.m = &views[3];
    return s;
}

Texture bake_m(const marschner_params_t &params, double tolerance, double floor)
{
    double beta_min = std::fmin(params.beta[0], std::fmin(params.beta[1], params.beta[2]));
    // Within the floor, |x| <= k beta with k^2 = 2 ln(1/floor), where |g''/g| <=
    // (1 + k^2)/beta^2; bilinear error is at most h^2/8 |g''|.
    double k2 = 2.0 * std::log(1.0 / floor);
    double h = beta_min * std::sqrt(8.0 * tolerance / (1.0 + k2));
    double texels = std::ceil(pi / h) + 1.0;
    if (!(texels <= 1 << 22))
        throw BakeError("M lookup: the tolerance and beta need more than 2^22 texels");
    Texture t;
    t.file_key = "M";
    t.x_axis = "theta_h";
    t.width = static_cast<int>(texels);
    t.height = 1;
    t.x_min = -0.5 * pi;
    t.x_max = 0.5 * pi;
    t.channels = {"M_R", "M_TT", "M_TRT"};
    t.texels.resize(static_cast<size_t>(t.width) * 3);
    for (int x = 0; x < t.width; ++x) {
        double theta_h = t.x_min + (t.x_max - t.x_min) * x / (t.width - 1);
        for (int p = 0; p < 3; ++p) {
            double b = params.beta[p], d = theta_h - params.alpha[p];
            t.texels[static_cast<size_t>(x) * 3 + p] =
                static_cast<float>(std::exp(-d * d / (2.0 * b * b)) / (b * std::sqrt(2.0 * pi)));
        }
    }
    return t;
}

Baked bake(const marschner_model_t *model, const marschner_table_t *table, double tolerance,
           double floor, const std::vector<std::pair<std::string, std::string>> &metadata)
{
    marschner_params_t params;
    params.size = sizeof params;
    if (marschner_model_get_params(model, &params) != MARSCHNER_SUCCESS)
        throw BakeError("cannot read the model's parameters");
    marschner_table_info_t info;
    info.size = sizeof info;
    marschner_table_get_info(table, &info);
    Baked b;
    b.m = bake_m(params, tolerance, floor);
    b.m.metadata = metadata;
    for (int p = 0; p < 3; ++p) {
        if (!info.theta_d_count[p]) continue;
        Texture &t = b.n[p];
        t.file_key = lobe_keys[p];
        t.x_axis = "phi";
        t.y_axis = "theta_d";
        t.width = static_cast<int>(info.phi_count[p]);
        t.height = static_cast<int>(info.theta_d_count[p]);
        t.x_min = 0.0;
        t.x_max = pi;
        t.y_min = info.theta_d_min;
        t.y_max = info.theta_d_max;
        t.channels = p == 0 ? std::vector<std::string>{"Y"} : std::vector<std::string>{"R", "G", "B"};
        t.texels.resize(static_cast<size_t>(t.width) * t.height * t.channels.size());
        marschner_result_t rc = marschner_table_get(table, p, t.texels.data(), t.texels.size());
        if (rc != MARSCHNER_SUCCESS)
            throw BakeError(std::string("reading the table: ") + marschner_result_message(rc));
        t.metadata = metadata;
        t.metadata.emplace_back("probe_error", number(info.probe_error[p]));
        b.has_n[p] = true;
    }
    return b;
}

std::string texture_path(const std::string &prefix, const std::string &key)
{
    return prefix + "-" + key + ".exr";
}

static void write_texture(const std::string &path, const Texture &t)
{
    for (float v : t.texels)
        if (!std::isfinite(v) || v < 0.0f)
            throw BakeError(path + ": a texel is negative or does not fit in a 32-bit float");
    try {
        Imf::Header header(t.width, t.height);
        header.compression() = Imf::ZIP_COMPRESSION;
        for (const std::string &c : t.channels) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
        header.insert(format_attribute, Imf::IntAttribute(1));
        header.insert("x.axis", Imf::StringAttribute(t.x_axis));
        header.insert("x.min", Imf::DoubleAttribute(t.x_min));
        header.insert("x.max", Imf::DoubleAttribute(t.x_max));
        if (t.height > 1) {
            header.insert("y.axis", Imf::StringAttribute(t.y_axis));
            header.insert("y.min", Imf::DoubleAttribute(t.y_min));
            header.insert("y.max", Imf::DoubleAttribute(t.y_max));
        }
        for (const auto &kv : t.metadata) header.insert(meta_prefix + kv.first, Imf::StringAttribute(kv.second));
        Imf::FrameBuffer fb;
        size_t nc = t.channels.size();
        for (size_t c = 0; c < nc; ++c)
            fb.insert(t.channels[c],
                      Imf::Slice(Imf::FLOAT, const_cast<char *>(reinterpret_cast<const char *>(t.texels.data() + c)),
                                 sizeof(float) * nc, sizeof(float) * nc * t.width));
        marschner_tools::CheckedExrStream stream(path);
        {
            Imf::OutputFile out(stream, header);
            out.setFrameBuffer(fb);
            out.writePixels(t.height);
        } // the offset table is written here
        stream.finish();
    } catch (const std::exception &e) {
        throw BakeError(path + ": cannot write the EXR file: " + e.what());
    }
}

std::vector<std::pair<std::string, std::string>> params_metadata(const marschner_params_t &p)
{
    auto list = [](const double *v) { return number(v[0]) + "," + number(v[1]) + "," + number(v[2]); };
    return {{"eta", number(p.eta)},
            {"sigma_a", list(p.sigma_a)},
            {"eccentricity", number(p.eccentricity)},
            {"alpha", list(p.alpha)},
            {"beta", list(p.beta)},
            {"glint_scale", number(p.glint_scale)},
            {"glint_width", number(p.glint_width)},
            {"glint_fade", number(p.glint_fade)},
            {"glint_limit", number(p.glint_limit)},
            {"kind", p.kind == MARSCHNER_KIND_KAJIYA_KAY ? "kajiya-kay" : "marschner"},
            {"azimuthal", p.azimuthal == MARSCHNER_AZIMUTHAL_EXACT ? "exact" : "cubic"},
            {"features", std::to_string(p.features)},
            {"longitudinal", p.longitudinal == MARSCHNER_LONGITUDINAL_DEON ? "deon" : "gaussian"},
            {"glint_mode", p.glint_mode == MARSCHNER_GLINT_CONSERVE ? "conserve" : "scale"}};
}

void write_baked(const std::string &prefix, const Baked &baked, const std::vector<std::string> &inputs)
{
    std::vector<const Texture *> all{&baked.m};
    for (int p = 0; p < 3; ++p)
        if (baked.has_n[p]) all.push_back(&baked.n[p]);
    std::vector<std::string> paths;
    for (const Texture *t : all) paths.push_back(texture_path(prefix, t->file_key));
    try {
        // Every texture to a temporary file, all renamed into place or none.
        marschner_tools::OutputFiles files(inputs, paths);
        try {
            for (size_t k = 0; k < all.size(); ++k) write_texture(files.temporary(paths[k]), *all[k]);
            files.commit();
        } catch (const std::exception &e) {
            throw BakeError(files.user_message(e.what()));
        }
    } catch (const marschner_tools::OutputError &e) {
        throw BakeError(e.what());
    }
    // Lobes not in this bake must not be read back from an older one.
    for (int p = 0; p < 3; ++p)
        if (!baked.has_n[p]) std::remove(texture_path(prefix, lobe_keys[p]).c_str());
}

static double double_attribute(const Imf::Header &h, const std::string &path, const char *name)
{
    const Imf::DoubleAttribute *a = h.findTypedAttribute<Imf::DoubleAttribute>(name);
    if (!a) throw BakeError(path + ": attribute " + name + " (double) is missing");
    double v = a->value();
    if (!std::isfinite(v)) throw BakeError(path + ": attribute " + name + " is not finite");
    return v;
}

static Texture read_texture(const std::string &path, const std::string &key,
                            const std::vector<std::string> &channels, int min_height)
{
    Texture t;
    t.file_key = key;
    t.channels = channels;
    try {
        Imf::InputFile in(path.c_str());
        const Imf::Header &h = in.header();
        const Imf::IntAttribute *format = h.findTypedAttribute<Imf::IntAttribute>(format_attribute);
        if (!format || format->value() != 1)
            throw BakeError(path + ": not a baked table (attribute marschner.bake = 1 missing)");
        Imath::Box2i dw = h.dataWindow();
        t.width = dw.max.x - dw.min.x + 1;
        t.height = dw.max.y - dw.min.y + 1;
        if (t.width < 2 || t.height < min_height || (min_height == 1 && t.height != 1))
            throw BakeError(path + ": " + std::to_string(t.width) + " x " + std::to_string(t.height) +
                            " texels: too few, or an M lookup of more than one row");
        for (const std::string &c : channels) {
            const Imf::Channel *ch = h.channels().findChannel(c);
            if (!ch) throw BakeError(path + ": channel " + c + " is missing");
            if (ch->type != Imf::FLOAT) throw BakeError(path + ": channel " + c + " is not 32-bit float");
            if (ch->xSampling != 1 || ch->ySampling != 1) throw BakeError(path + ": channel " + c + " is subsampled");
        }
        t.x_min = double_attribute(h, path, "x.min");
        t.x_max = double_attribute(h, path, "x.max");
        if (!(t.x_min < t.x_max)) throw BakeError(path + ": x.min is not below x.max");
        if (t.height > 1) {
            t.y_min = double_attribute(h, path, "y.min");
            t.y_max = double_attribute(h, path, "y.max");
            if (!(t.y_min < t.y_max)) throw BakeError(path + ": y.min is not below y.max");
        }
        size_t nc = channels.size();
        t.texels.assign(static_cast<size_t>(t.width) * t.height * nc, NAN);
        Imf::FrameBuffer fb;
        char *base = reinterpret_cast<char *>(t.texels.data()) -
                     (static_cast<long>(dw.min.y) * t.width + dw.min.x) * static_cast<long>(sizeof(float) * nc);
        for (size_t c = 0; c < nc; ++c)
            fb.insert(channels[c], Imf::Slice(Imf::FLOAT, base + sizeof(float) * c, sizeof(float) * nc,
                                              sizeof(float) * nc * t.width));
        in.setFrameBuffer(fb);
        in.readPixels(dw.min.y, dw.max.y);
    } catch (const BakeError &) {
        throw;
    } catch (const std::exception &e) {
        throw BakeError(path + ": cannot read the EXR file: " + e.what());
    }
    for (size_t k = 0; k < t.texels.size(); ++k)
        if (!std::isfinite(t.texels[k]) || t.texels[k] < 0.0f) {
            size_t texel = k / channels.size();
            throw BakeError(path + ": texel (" + std::to_string(texel % t.width) + ", " +
                            std::to_string(texel / t.width) + "), channel " +
                            channels[k % channels.size()] + ": negative or not finite");
        }
    return t;
}

static bool exists(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    return static_cast<bool>(f);
}

Baked read_baked(const std::string &prefix)
{
    Baked b;
    std::string m_path = texture_path(prefix, "M");
    if (!exists(m_path)) throw BakeError(m_path + ": no such file");
    b.m = read_texture(m_path, "M", {"M_R", "M_TT", "M_TRT"}, 1);
    int found = 0;
    for (int p = 0; p < 3; ++p) {
        std::string path = texture_path(prefix, lobe_keys[p]);
        if (!exists(path)) continue;
        b.n[p] = read_texture(path, lobe_keys[p],
                              p == 0 ? std::vector<std::string>{"Y"} : std::vector<std::string>{"R", "G", "B"}, 2);
        if (b.n[p].x_min != 0.0 || std::fabs(b.n[p].x_max - pi) > 1e-12 || b.n[p].y_min < 0.0 ||
            b.n[p].y_max > 0.5 * pi + 1e-12)
            throw BakeError(path + ": phi must span [0, pi] and theta_d lie in [0, pi/2]");
        b.has_n[p] = true;
        ++found;
    }
    if (!found) throw BakeError(prefix + ": no N file (" + texture_path(prefix, "N_R") + " and so on)");
    return b;
}

} // namespace marschner_bake
