#include "render/png_codec.h"

#include <fcntl.h>
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "render/render_error.h"

namespace subfdc::render {
namespace {

// libpng reports errors through longjmp by default; these callbacks turn them into exceptions
// thrown across libpng's C frames, which is safe because libpng keeps no state that needs
// unwinding beyond what png_destroy_*_struct frees.
[[noreturn]] void PngError(png_structp, png_const_charp message) {
  throw RenderError(std::string("libpng: ") + message);
}
void PngWarning(png_structp, png_const_charp) {}

void AppendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}
void NoFlush(png_structp) {}

struct ReadCursor {
  const std::vector<std::uint8_t>* bytes;
  std::size_t offset;
};
void ReadBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* cursor = static_cast<ReadCursor*>(png_get_io_ptr(png));
  if (cursor->offset + length > cursor->bytes->size()) {
    throw RenderError("PNG data ends early");
  }
  std::memcpy(data, cursor->bytes->data() + cursor->offset, length);
  cursor->offset += length;
}

}  // namespace

std::vector<std::uint8_t> EncodePng(const Image& image, const PngCompression& compression) {
  if (compression.zlib_level < 0 || compression.zlib_level > 9) {
    throw RenderError("PngCompression.zlib_level = " + std::to_string(compression.zlib_level) +
                      ": must be 0 to 9");
  }
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
    throw RenderError("EncodePng: image of " + std::to_string(image.width) + "x" +
                      std::to_string(image.height) + " with " + std::to_string(image.rgba.size()) +
                      " bytes is not a consistent RGBA image");
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, PngError, PngWarning);
  if (png == nullptr) throw RenderError("png_create_write_struct failed");
  png_infop info = png_create_info_struct(png);
  std::vector<std::uint8_t> out;
  try {
    if (info == nullptr) throw RenderError("png_create_info_struct failed");
    png_set_write_fn(png, &out, AppendBytes, NoFlush);
    png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, compression.zlib_level);
    png_set_filter(png, PNG_FILTER_TYPE_BASE,
                   compression.adaptive_filter ? PNG_ALL_FILTERS : PNG_FILTER_NONE);
    png_write_info(png, info);
    png_set_filler(png, 0, PNG_FILLER_AFTER);  // the input rows carry alpha: strip it
    std::vector<png_bytep> rows(image.height);
    for (int y = 0; y < image.height; ++y) {
      rows[y] = const_cast<png_bytep>(image.Pixel(0, y));
    }
    png_write_image(png, rows.data());
    png_write_end(png, nullptr);
  } catch (...) {
    png_destroy_write_struct(&png, &info);
    throw;
  }
  png_destroy_write_struct(&png, &info);
  return out;
}

Image DecodePng(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) {
    throw RenderError("DecodePng: the data is not a PNG (bad signature)");
  }
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, PngError, PngWarning);
  if (png == nullptr) throw RenderError("png_create_read_struct failed");
  png_infop info = png_create_info_struct(png);
  Image image;
  try {
    if (info == nullptr) throw RenderError("png_create_info_struct failed");
    ReadCursor cursor{&bytes, 0};
    png_set_read_fn(png, &cursor, ReadBytes);
    png_read_info(png, info);
    png_set_expand(png);
    png_set_strip_16(png);
    png_set_gray_to_rgb(png);
    png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
    png_read_update_info(png, info);
    image.width = static_cast<int>(png_get_image_width(png, info));
    image.height = static_cast<int>(png_get_image_height(png, info));
    if (png_get_rowbytes(png, info) != static_cast<std::size_t>(image.width) * 4) {
      throw RenderError("DecodePng: unexpected row size");
    }
    image.rgba.resize(static_cast<std::size_t>(image.width) * image.height * 4);
    std::vector<png_bytep> rows(image.height);
    for (int y = 0; y < image.height; ++y) {
      rows[y] = image.rgba.data() + static_cast<std::size_t>(y) * image.width * 4;
    }
    png_read_image(png, rows.data());
    png_read_end(png, nullptr);
  } catch (...) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw;
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

void WriteFileAtomically(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  const std::filesystem::path target(path);
  const std::filesystem::path folder =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::string temp = (folder / ("." + target.filename().string() + ".XXXXXX")).string();
  const int fd = mkstemp(temp.data());
  if (fd < 0) {
    throw RenderError("cannot create a temporary file next to '" + path +
                      "': " + std::strerror(errno));
  }
  auto fail = [&](const char* step) {
    const std::string reason = std::strerror(errno);
    close(fd);
    unlink(temp.c_str());
    throw RenderError(std::string(step) + " '" + temp + "' for '" + path + "': " + reason);
  };
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write");
    }
    written += static_cast<std::size_t>(n);
  }
  if (fchmod(fd, 0644) != 0) fail("cannot chmod");
  if (fsync(fd) != 0) fail("cannot fsync");
  if (close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    unlink(temp.c_str());
    throw RenderError("cannot close '" + temp + "': " + reason);
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    unlink(temp.c_str());
    throw RenderError("cannot rename '" + temp + "' to '" + path + "': " + reason);
  }
}

}  // namespace subfdc::render
