#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/image.h"

namespace subfdc::render {

/// Encodes `image` as an 8-bit RGB PNG (the alpha channel is dropped: figures are opaque) with
/// libpng. No time stamp or text chunk is written, so the bytes depend on the pixels only.
std::vector<std::uint8_t> EncodePng(const Image& image);

/// Decodes a PNG (any colour type libpng reads) into 8-bit RGBA. Throws RenderError if the bytes
/// are not a PNG.
Image DecodePng(const std::vector<std::uint8_t>& png);

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, flushed with fsync,
/// then renamed over `path`, so a reader never sees half a file. Throws RenderError on failure.
void WriteFileAtomically(const std::string& path, const std::vector<std::uint8_t>& bytes);

}  // namespace subfdc::render
