// The OpenEXR table format (docs/tables.md): float channels R, G, B and, when
// present, sigma_R, sigma_G, sigma_B; phi_r along x, (theta_i, phi_i, theta_r)
// along y with theta_r fastest; each axis's range in double attributes
// <axis>.min, <axis>.max, <axis>.count; metadata in string attributes meta:<key>.
#include "table.h"
#include "exr_scan.h"

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include "exr_stream.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>

namespace marschner_tables {

namespace {

// Axes in EXR order: x first, then y from fastest to slowest.
const char *const axis_names[4] = {"phi_r", "theta_r", "phi_i", "theta_i"};
const char *const value_channels[3] = {"R", "G", "B"};
const char *const sigma_channels[3] = {"sigma_R", "sigma_G", "sigma_B"};
const char *const format_attribute = "marschner.table";
const char *const meta_prefix = "meta:";

double axis_value(const Sample &s, int axis)
{
    switch (axis) {
    case 0: return s.phi_r;
    case 1: return s.theta_r;
    case 2: return s.phi_i;
    default: return s.theta_i;
    }
}

struct Axis {
    double min = 0.0, max = 0.0;
    int count = 1;
    double at(int k) const { return count == 1 ? min : min + (max - min) * k / (count - 1); }
};

// The uniform grid of one axis from the samples' values, or a message why not.
bool make_axis(const std::vector<Sample> &samples, int axis, Axis &out, std::string &why)
{
    std::vector<double> v;
    v.reserve(samples.size());
    for (const Sample &s : samples) v.push_back(axis_value(s, axis));
    std::sort(v.begin(), v.end());
    std::vector<double> distinct;
    for (double x : v)
        if (distinct.empty() || x - distinct.back() > 1e-9 * std::max(1.0, std::fabs(x)))
            distinct.push_back(x);
    out.min = distinct.front();
    out.max = distinct.back();
    out.count = static_cast<int>(distinct.size());
    for (int k = 0; k < out.count; ++k)
        if (std::fabs(distinct[k] - out.at(k)) > 1e-6 * std::max(1.0, std::fabs(distinct[k]))) {
            why = std::string("the values of ") + axis_names[axis] + " are not evenly spaced";
            return false;
        }
    return true;
}

int index_on(const Axis &a, double x)
{
    if (a.count == 1) return 0;
    return static_cast<int>(std::lround((x - a.min) / (a.max - a.min) * (a.count - 1)));
}

} // namespace

void write_exr_file(const std::string &path, const Table &table)
{
    Axis axes[4];
    std::string why;
    for (int a = 0; a < 4; ++a)
        if (!make_axis(table.samples, a, axes[a], why))
            throw TableError(path + ": an EXR table needs a full, evenly spaced grid: " + why +
                             " (write CSV instead)");
    long width = axes[0].count;
    long height = static_cast<long>(axes[1].count) * axes[2].count * axes[3].count;
    if (static_cast<double>(width) * height != static_cast<double>(table.samples.size()))
        throw TableError(path + ": an EXR table needs a full grid: " +
                         std::to_string(table.samples.size()) + " samples for " +
                         std::to_string(width) + " x " + std::to_string(height) + " cells");

    int channels = table.has_sigma ? 6 : 3;
    std::vector<std::vector<float>> planes(channels, std::vector<float>(width * height));
    std::vector<char> filled(width * height, 0);
    for (const Sample &s : table.samples) {
        int x = index_on(axes[0], s.phi_r);
        long y = (static_cast<long>(index_on(axes[3], s.theta_i)) * axes[2].count +
                  index_on(axes[2], s.phi_i)) * axes[1].count + index_on(axes[1], s.theta_r);
        long cell = y * width + x;
        if (filled[cell])
            throw TableError(path + ": an EXR table needs a full grid: two samples share "
                             "one cell (pixel " + std::to_string(x) + ", " + std::to_string(y) + ")");
        filled[cell] = 1;
        for (int c = 0; c < 3; ++c) {
            planes[c][cell] = static_cast<float>(s.value[c]);
            if (table.has_sigma) planes[3 + c][cell] = static_cast<float>(s.sigma[c]);
        }
    }
    for (int c = 0; c < channels; ++c)
        for (float v : planes[c])
            if (!std::isfinite(v))
                throw TableError(path + ": a value does not fit in a 32-bit float");

    try {
        Imf::Header header(static_cast<int>(width), static_cast<int>(height));
        header.compression() = Imf::ZIP_COMPRESSION;
        for (int c = 0; c < channels; ++c)
            header.channels().insert(c < 3 ? value_channels[c] : sigma_channels[c - 3],
                                     Imf::Channel(Imf::FLOAT));
        header.insert(format_attribute, Imf::IntAttribute(1));
        for (int a = 0; a < 4; ++a) {
            std::string n = axis_names[a];
            header.insert(n + ".min", Imf::DoubleAttribute(axes[a].min));
            header.insert(n + ".max", Imf::DoubleAttribute(axes[a].max));
            header.insert(n + ".count", Imf::IntAttribute(axes[a].count));
        }
        for (const auto &kv : table.metadata)
            header.insert(meta_prefix + kv.first, Imf::StringAttribute(kv.second));

        Imf::FrameBuffer fb;
        for (int c = 0; c < channels; ++c)
            fb.insert(c < 3 ? value_channels[c] : sigma_channels[c - 3],
                      Imf::Slice(Imf::FLOAT, reinterpret_cast<char *>(planes[c].data()),
                                 sizeof(float), sizeof(float) * width));
        marschner_tools::CheckedExrStream stream(path);
        {
            Imf::OutputFile out(stream, header);
            out.setFrameBuffer(fb);
            out.writePixels(static_cast<int>(height));
        } // the offset table is written here
        stream.finish();
    } catch (const std::exception &e) {
        throw TableError(path + ": cannot write the EXR file: " + e.what());
    }
}

Table read_exr(const std::string &path)
{
    Table table;
    // Before OpenEXR sees the file: its sizes and data window against the file's own.
    scan_exr(path);
    try {
        Imf::InputFile in(path.c_str());
        const Imf::Header &h = in.header();
        if (!h.findTypedAttribute<Imf::IntAttribute>(format_attribute))
            throw TableError(path + ": not a table (the attribute " + format_attribute +
                             " is missing)");
        Axis axes[4];
        for (int a = 0; a < 4; ++a) {
            std::string n = axis_names[a];
            auto *mn = h.findTypedAttribute<Imf::DoubleAttribute>(n + ".min");
            auto *mx = h.findTypedAttribute<Imf::DoubleAttribute>(n + ".max");
            auto *ct = h.findTypedAttribute<Imf::IntAttribute>(n + ".count");
            if (!mn || !mx || !ct)
                throw TableError(path + ": the range of axis " + n +
                                 " is missing (double " + n + ".min, " + n + ".max, int " +
                                 n + ".count)");
            axes[a].min = mn->value();
            axes[a].max = mx->value();
            axes[a].count = ct->value();
            bool theta = a == 1 || a == 3;
            double limit = theta ? 90.0 : 360.0;
            if (axes[a].count < 1 || !(std::fabs(axes[a].min) <= limit) ||
                !(std::fabs(axes[a].max) <= limit) || axes[a].max < axes[a].min ||
                (axes[a].count == 1 && axes[a].max != axes[a].min))
                throw TableError(path + ": the range of axis " + n + " is invalid");
        }
        Imath::Box2i dw = h.dataWindow();
        long width = static_cast<long>(dw.max.x) - dw.min.x + 1;
        long height = static_cast<long>(dw.max.y) - dw.min.y + 1;
        // The product of three counts can pass long's range (a fuzzer found it): in
        // double, exact wherever it could equal a height, which is below 2^33.
        double want_h = static_cast<double>(axes[1].count) * axes[2].count * axes[3].count;
        if (width != axes[0].count || static_cast<double>(height) != want_h) {
            char need[64];
            std::snprintf(need, sizeof need, "%.17g", want_h);
            throw TableError(path + ": the image is " + std::to_string(width) + " x " +
                             std::to_string(height) + " pixels but the axes need " +
                             std::to_string(axes[0].count) + " x " + need);
        }

        int present_values = 0, present_sigmas = 0;
        for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
            std::string n = it.name();
            bool known = false;
            for (int c = 0; c < 3; ++c) {
                if (n == value_channels[c]) { known = true; ++present_values; }
                if (n == sigma_channels[c]) { known = true; ++present_sigmas; }
            }
            if (!known) throw TableError(path + ": unknown channel '" + n + "'");
            if (it.channel().type != Imf::FLOAT)
                throw TableError(path + ": channel '" + n + "' is not 32-bit float");
            if (it.channel().xSampling != 1 || it.channel().ySampling != 1)
                throw TableError(path + ": channel '" + n + "' is subsampled");
        }
        if (present_values != 3) throw TableError(path + ": the channels R, G, B are not all present");
        if (present_sigmas != 0 && present_sigmas != 3)
            throw TableError(path + ": some but not all of sigma_R, sigma_G, sigma_B are present");
        table.has_sigma = present_sigmas == 3;

        int channels = table.has_sigma ? 6 : 3;
        std::vector<std::vector<float>> planes(channels, std::vector<float>(width * height));
        Imf::FrameBuffer fb;
        for (int c = 0; c < channels; ++c) {
            // The base pointer is shifted so the data window's corner lands at element 0.
            char *base = reinterpret_cast<char *>(planes[c].data()) -
                         (static_cast<long>(dw.min.x) + static_cast<long>(dw.min.y) * width) *
                             static_cast<long>(sizeof(float));
            fb.insert(c < 3 ? value_channels[c] : sigma_channels[c - 3],
                      Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * width));
        }
        in.setFrameBuffer(fb);
        try {
            in.readPixels(dw.min.y, dw.max.y);
        } catch (const std::exception &e) {
            throw TableError(path + ": corrupt or truncated pixel data: " + e.what());
        }

        for (auto it = h.begin(); it != h.end(); ++it) {
            std::string n = it.name();
            if (n.compare(0, std::string(meta_prefix).size(), meta_prefix) != 0) continue;
            auto *s = dynamic_cast<const Imf::StringAttribute *>(&it.attribute());
            std::string key = n.substr(std::string(meta_prefix).size());
            if (!s) throw TableError(path + ": metadata attribute '" + n + "' is not a string");
            if (!metadata_key_ok(key))
                throw TableError(path + ": metadata key '" + key + "' is malformed");
            // A string attribute may hold any bytes (a NUL, a line break): the rule
            // the CSV reader and the writer apply.
            std::string problem = metadata_value_problem(s->value());
            if (!problem.empty())
                throw TableError(path + ": metadata value of '" + key + "' " + problem);
            table.metadata.emplace_back(key, s->value());
        }

        table.samples.reserve(width * height);
        for (long y = 0; y < height; ++y)
            for (long x = 0; x < width; ++x) {
                long cell = y * width + x;
                Sample s;
                s.phi_r = axes[0].at(static_cast<int>(x));
                long rest = y;
                s.theta_r = axes[1].at(static_cast<int>(rest % axes[1].count));
                rest /= axes[1].count;
                s.phi_i = axes[2].at(static_cast<int>(rest % axes[2].count));
                s.theta_i = axes[3].at(static_cast<int>(rest / axes[2].count));
                for (int c = 0; c < channels; ++c) {
                    double v = planes[c][cell];
                    const char *name = c < 3 ? value_channels[c] : sigma_channels[c - 3];
                    std::string where = path + ": pixel (" + std::to_string(x) + ", " +
                                        std::to_string(y) + "), channel " + name;
                    if (!std::isfinite(v)) throw TableError(where + ": not a finite number");
                    if (c >= 3 && v < 0.0) throw TableError(where + ": a sigma is negative");
                    if (c < 3) s.value[c] = v; else s.sigma[c - 3] = v;
                }
                table.samples.push_back(s);
            }
    } catch (const TableError &) {
        throw;
    } catch (const std::exception &e) {
        throw TableError(path + ": not a readable EXR file: " + e.what());
    }
    if (table.samples.empty()) throw TableError(path + ": the table has no samples");
    return table;
}

} // namespace marschner_tables
