#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/image.h"

namespace subfdc::render {

/// How EncodePng compresses. The default was chosen on the project's own figures (table and
/// command in docs/performance.md, "Figures"): zlib level 3 with no row filter encodes them 2.9x
/// faster than level 6 with libpng's adaptive filter (8 ms instead of 24 ms a figure), for 45 %
/// more bytes (57 kB instead of 39 kB). The adaptive filter tries all five filters on every row,
/// which costs more than the deflate itself, and gains little on flat colour; levels 4 and up
/// switch zlib to lazy matching, 1.6x the time of level 3.
struct PngCompression {
  int zlib_level = 3;            // 0 (stored) to 9 (smallest)
  bool adaptive_filter = false;  // false: filter type None on every row; true: libpng's choice
};

/// Encodes `image` as an 8-bit RGB PNG (the alpha channel is dropped: figures are opaque) with
/// libpng. No time stamp or text chunk is written, so the bytes depend on the pixels and
/// `compression` only. Throws RenderError for an inconsistent image or a zlib level outside 0-9.
std::vector<std::uint8_t> EncodePng(const Image& image, const PngCompression& compression = {});

/// Decodes a PNG (any colour type libpng reads) into 8-bit RGBA. Throws RenderError if the bytes
/// are not a PNG.
Image DecodePng(const std::vector<std::uint8_t>& png);

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, flushed with fsync,
/// then renamed over `path`, so a reader never sees half a file. Throws RenderError on failure.
void WriteFileAtomically(const std::string& path, const std::vector<std::uint8_t>& bytes);

}  // namespace subfdc::render
