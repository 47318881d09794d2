// A check of an OpenEXR file's structure in plain C++, before OpenEXR opens it:
// OpenEXR 3.1 allocates what a header's attribute sizes and data window claim
// before it finds the file too short for them (docs/tables.md, "Bounded memory").
#ifndef MARSCHNER_TABLES_EXR_SCAN_H
#define MARSCHNER_TABLES_EXR_SCAN_H

#include <cstdint>
#include <string>

namespace marschner_tables {

// What the scan found out about a file it accepted.
struct ExrLayout {
    uint64_t file_bytes = 0;
    uint64_t pixels = 0;         // data window width times height
    uint64_t pixel_bytes = 0;    // decoded bytes of every channel over the window
    uint64_t packed_bytes = 0;   // bytes of chunk data the offset table points at
    int compression = 0;         // OpenEXR's code, 0 = none
};

// Most decoded pixels per byte of file a table may claim once it exceeds
// kExrPixelFloor pixels: every pixel becomes a Sample of 80 bytes plus its planes,
// so 2 per byte keeps a reader of a 1 MB file near 200 MB. A dense traced table
// takes 0.6 pixels per byte (ZIP); an uncompressed one at most 1/12.
constexpr uint64_t kExrPixelsPerByte = 2;
constexpr uint64_t kExrPixelFloor = uint64_t(1) << 19;
// Most decoded bytes one compressed chunk may claim per packed byte: deflate's
// own limit is 1032:1; PIZ's Huffman run codes and RLE stay below it.
constexpr uint64_t kExrChunkRatio = 2048;

// Most attributes a header may have: a table writes 19 of its own plus one per
// metadata key. OpenEXR keeps each in a map node of about 850 bytes whatever its
// size in the file (as few as 12 bytes), so their count, not the file's size,
// bounds that memory: 4096 take about 3.5 MB.
constexpr uint64_t kExrMaxAttributes = 4096;

// Throws TableError naming path and what is wrong when the file is not a
// single-part scanline EXR whose attributes (at most kExrMaxAttributes), offset
// table and chunks fit inside the file and whose data window these limits allow.
ExrLayout scan_exr(const std::string &path);

} // namespace marschner_tables

#endif
