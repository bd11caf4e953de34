#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "render/png_codec.h"
#include "render/render_error.h"

namespace subfdc::render {
namespace {

Image Gradient(int w, int h) {
  Image img{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 4)};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.rgba.data() + (static_cast<std::size_t>(y) * w + x) * 4;
      p[0] = static_cast<std::uint8_t>(x * 7);
      p[1] = static_cast<std::uint8_t>(y * 13);
      p[2] = static_cast<std::uint8_t>(x ^ y);
      p[3] = 255;
    }
  }
  return img;
}

TEST(PngCodec, RoundTripsPixelsExactly) {
  const Image img = Gradient(37, 23);
  const std::vector<std::uint8_t> png = EncodePng(img);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  const Image back = DecodePng(png);
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 23);
  EXPECT_EQ(back.rgba, img.rgba);
  EXPECT_EQ(EncodePng(img), png);  // no time stamp: same pixels, same bytes
}

TEST(PngCodec, EveryCompressionSettingDecodesToTheSamePixels) {
  const Image img = Gradient(64, 48);
  std::size_t stored = 0, smallest = SIZE_MAX;
  for (int level : {0, 1, 3, 6, 9}) {
    for (bool adaptive : {false, true}) {
      const std::vector<std::uint8_t> png = EncodePng(img, {level, adaptive});
      EXPECT_EQ(DecodePng(png).rgba, img.rgba) << "level " << level << " adaptive " << adaptive;
      if (level == 0 && !adaptive) stored = png.size();
      smallest = std::min(smallest, png.size());
    }
  }
  // Level 0 stores the 64 x 48 x 3 bytes plus one filter byte per row: the settings take effect.
  EXPECT_GT(stored, 64u * 48u * 3u + 48u);
  EXPECT_LT(smallest, stored / 2);
  EXPECT_THROW(EncodePng(img, {10, false}), RenderError);
  EXPECT_THROW(EncodePng(img, {-1, false}), RenderError);
}

TEST(PngCodec, RejectsWhatIsNotAPng) {
  EXPECT_THROW(DecodePng({1, 2, 3}), RenderError);
  std::vector<std::uint8_t> truncated = EncodePng(Gradient(8, 8));
  truncated.resize(truncated.size() / 2);
  EXPECT_THROW(DecodePng(truncated), RenderError);
  EXPECT_THROW(EncodePng(Image{4, 4, {}}), RenderError);
}

TEST(PngCodec, WritesFilesAtomically) {
  const auto dir = std::filesystem::temp_directory_path() / "subfdc_render_png_test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "figure.png").string();
  const std::vector<std::uint8_t> bytes = EncodePng(Gradient(5, 5));
  WriteFileAtomically(path, bytes);
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> read((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(read, bytes);
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);  // no temporary left behind
  EXPECT_THROW(WriteFileAtomically((dir / "missing" / "x.png").string(), bytes), RenderError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace subfdc::render
