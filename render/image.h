#pragma once

#include <cstdint>
#include <vector>

namespace subfdc::render {

/// 8-bit RGBA pixels, rows top to bottom (row 0 is the top of the figure), no padding.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4

  const std::uint8_t* Pixel(int x, int y) const {
    return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
  }
};

}  // namespace subfdc::render
