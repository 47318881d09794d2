// The structure of an OpenEXR file (openexr.com, "OpenEXR File Layout"): magic,
// version and flags, attributes (name, type, int32 size, value) up to an empty
// name, the offset table (one uint64 a chunk), then chunks (int32 y, int32
// size, data). Every number is little-endian.
#include "exr_scan.h"

#include "table.h"

#include <algorithm>
#include <fstream>
#include <vector>

namespace marschner_tables {

namespace {

// Bounded reads from the file: each one fails with a message rather than
// reading past the end.
class Reader {
public:
    Reader(const std::string &path) : path_(path), in_(path, std::ios::binary)
    {
        if (!in_) throw TableError(path + ": not a readable EXR file: cannot open it");
        in_.seekg(0, std::ios::end);
        size_ = static_cast<uint64_t>(in_.tellg());
        in_.seekg(0);
    }
    uint64_t size() const { return size_; }
    uint64_t at() const { return at_; }
    uint64_t left() const { return size_ - at_; }

    [[noreturn]] void fail(const std::string &why) const
    {
        throw TableError(path_ + ": not a readable EXR file: " + why);
    }
    void seek(uint64_t to, const char *what)
    {
        if (to > size_) fail(std::string(what) + " lies past the end of the file");
        at_ = to;
        in_.seekg(static_cast<std::streamoff>(to));
    }
    void bytes(void *out, uint64_t n, const char *what)
    {
        if (n > left()) fail(std::string("the file ends inside ") + what);
        in_.read(static_cast<char *>(out), static_cast<std::streamsize>(n));
        if (!in_) fail(std::string("cannot read ") + what);
        at_ += n;
    }
    uint64_t little(int n, const char *what)
    {
        unsigned char b[8];
        bytes(b, static_cast<uint64_t>(n), what);
        uint64_t v = 0;
        for (int k = n - 1; k >= 0; --k) v = v << 8 | b[k];
        return v;
    }
    int32_t int32(const char *what) { return static_cast<int32_t>(little(4, what)); }
    // A null-terminated name of at most `longest` characters.
    std::string name(size_t longest, const char *what)
    {
        std::string s;
        for (;;) {
            char c;
            bytes(&c, 1, what);
            if (c == '\0') return s;
            if (s.size() == longest)
                fail(std::string(what) + " is longer than " + std::to_string(longest) + " characters");
            s += c;
        }
    }

private:
    std::string path_;
    std::ifstream in_;
    uint64_t size_ = 0, at_ = 0;
};

struct Header {
    bool have_window = false, have_compression = false, have_channels = false;
    int32_t window[4] = {0, 0, 0, 0}; // xMin, yMin, xMax, yMax
    int compression = 0;
    uint64_t bytes_per_pixel = 0;
};

// Lines a chunk holds, by compression code (OpenEXR's NONE ... DWAB).
int lines_per_chunk(int compression)
{
    static const int lines[10] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};
    return lines[compression];
}

// The channel list: name, int32 type (0 uint, 1 half, 2 float), four bytes of
// pLinear and reserve, int32 x and y sampling; an empty name ends it.
uint64_t channel_bytes(const std::vector<unsigned char> &v, Reader &r)
{
    uint64_t total = 0;
    size_t k = 0;
    for (;;) {
        size_t end = k;
        while (end < v.size() && v[end] != 0) ++end;
        if (end >= v.size()) r.fail("the channel list is not terminated");
        if (end == k) return total;
        std::string name(v.begin() + static_cast<long>(k), v.begin() + static_cast<long>(end));
        k = end + 1;
        if (v.size() - k < 16) r.fail("the channel list ends inside channel '" + name + "'");
        auto at = [&](size_t o) {
            return static_cast<int32_t>(uint32_t(v[k + o]) | uint32_t(v[k + o + 1]) << 8 |
                                        uint32_t(v[k + o + 2]) << 16 | uint32_t(v[k + o + 3]) << 24);
        };
        int32_t type = at(0);
        if (type < 0 || type > 2) r.fail("channel '" + name + "' has an unknown pixel type");
        if (at(8) != 1 || at(12) != 1)
            r.fail("channel '" + name + "' is subsampled");
        total += type == 1 ? 2 : 4;
        k += 16;
    }
}

void read_attribute(Reader &r, bool long_names, Header &h)
{
    size_t longest = long_names ? 255 : 31;
    std::string name = r.name(longest, "an attribute name");
    if (name.empty()) return;
    std::string type = r.name(longest, "an attribute type");
    int32_t size = r.int32("an attribute size");
    if (size < 0 || static_cast<uint64_t>(size) > r.left())
        r.fail("attribute '" + name + "' claims " + std::to_string(size) + " bytes; " +
               std::to_string(r.left()) + " are left in the file");
    std::vector<unsigned char> v(static_cast<size_t>(size));
    r.bytes(v.data(), v.size(), "an attribute value");
    if (name == "dataWindow") {
        if (type != "box2i" || size != 16) r.fail("dataWindow is not a box2i");
        for (int q = 0; q < 4; ++q)
            h.window[q] = static_cast<int32_t>(uint32_t(v[4 * q]) | uint32_t(v[4 * q + 1]) << 8 |
                                               uint32_t(v[4 * q + 2]) << 16 |
                                               uint32_t(v[4 * q + 3]) << 24);
        h.have_window = true;
    } else if (name == "compression") {
        if (type != "compression" || size != 1 || v[0] > 9) r.fail("unknown compression");
        h.compression = v[0];
        h.have_compression = true;
    } else if (name == "channels") {
        if (type != "chlist") r.fail("channels is not a chlist");
        h.bytes_per_pixel = channel_bytes(v, r);
        h.have_channels = true;
    }
}

Header read_header(Reader &r)
{
    if (r.little(4, "the magic number") != 20000630)
        r.fail("the magic number is not OpenEXR's");
    uint64_t version = r.little(4, "the version");
    if ((version & 0xff) != 2) r.fail("version " + std::to_string(version & 0xff) + " is not 2");
    if (version & 0x200) r.fail("a tiled file; a table is stored in scanlines");
    if (version & 0x800) r.fail("deep data; a table is a flat image");
    if (version & 0x1000) r.fail("a multi-part file; a table is one part");
    Header h;
    // Every attribute takes at least 7 bytes, so the loop ends within the file.
    for (uint64_t count = 0;; ++count) {
        uint64_t before = r.at();
        read_attribute(r, (version & 0x400) != 0, h);
        if (r.at() == before + 1) break; // the empty name that ends the header
        if (count == kExrMaxAttributes)
            r.fail("the header has more than " + std::to_string(kExrMaxAttributes) +
                   " attributes (a table has 19 and one per metadata key)");
    }
    if (!h.have_window || !h.have_compression || !h.have_channels)
        r.fail("the header lacks dataWindow, compression or channels");
    return h;
}

} // namespace

ExrLayout scan_exr(const std::string &path)
{
    Reader r(path);
    Header h = read_header(r);
    int64_t width = int64_t(h.window[2]) - h.window[0] + 1;
    int64_t height = int64_t(h.window[3]) - h.window[1] + 1;
    if (width < 1 || height < 1) r.fail("the data window is empty");
    ExrLayout out;
    out.file_bytes = r.size();
    out.compression = h.compression;
    out.pixels = static_cast<uint64_t>(width) * static_cast<uint64_t>(height);
    out.pixel_bytes = out.pixels * h.bytes_per_pixel;
    uint64_t allowed = kExrPixelFloor + kExrPixelsPerByte * r.size();
    if (out.pixels > allowed)
        throw TableError(path + ": the data window (" + std::to_string(width) + " x " +
                         std::to_string(height) + " pixels) is larger than a " +
                         std::to_string(r.size()) + "-byte table may claim (" +
                         std::to_string(allowed) + " pixels: " +
                         std::to_string(kExrPixelsPerByte) + " a byte beyond " +
                         std::to_string(kExrPixelFloor) + ")");

    uint64_t lines = static_cast<uint64_t>(lines_per_chunk(h.compression));
    uint64_t chunks = (static_cast<uint64_t>(height) + lines - 1) / lines;
    if (chunks > r.left() / 8)
        r.fail("the offset table of " + std::to_string(chunks) + " chunks is longer than the file");
    std::vector<uint64_t> offsets(static_cast<size_t>(chunks));
    for (uint64_t &o : offsets) o = r.little(8, "the offset table");
    uint64_t table_end = r.at();
    uint64_t row_bytes = static_cast<uint64_t>(width) * h.bytes_per_pixel;
    for (uint64_t c = 0; c < chunks; ++c) {
        std::string which = "chunk " + std::to_string(c + 1) + " of " + std::to_string(chunks);
        if (offsets[c] < table_end || offsets[c] > r.size() - 8)
            r.fail(which + " starts outside the file (no pixel data there)");
        r.seek(offsets[c], "a chunk");
        r.int32("a chunk's line");
        int32_t packed = r.int32("a chunk's size");
        if (packed < 0 || static_cast<uint64_t>(packed) > r.left())
            r.fail(which + " claims " + std::to_string(packed) + " bytes; " +
                   std::to_string(r.left()) + " are left in the file");
        uint64_t first = c * lines;
        uint64_t rows = std::min<uint64_t>(lines, static_cast<uint64_t>(height) - first);
        uint64_t unpacked = rows * row_bytes;
        // Uncompressed data is all there; compressed data expands by a bounded ratio.
        uint64_t most = h.compression == 0 ? static_cast<uint64_t>(packed)
                                           : kExrChunkRatio * static_cast<uint64_t>(packed) + 64;
        if (unpacked > most)
            r.fail(which + " holds " + std::to_string(packed) + " bytes for " +
                   std::to_string(unpacked) + " bytes of pixels");
        out.packed_bytes += static_cast<uint64_t>(packed);
    }
    return out;
}

} // namespace marschner_tables
