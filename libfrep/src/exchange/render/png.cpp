// SPDX-License-Identifier: MIT
// PNG reading and writing through libpng's simplified API (the only file that includes png.h).
#include "frep/exchange/png.hpp"

#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "frep/error.hpp"

namespace frep::exchange {
namespace {

[[noreturn]] void io_error(const std::string& path, const std::string& what) {
  throw Error(ErrorCode::Io, path, "cannot write '" + path + "': " + what);
}

}  // namespace

void write_png(const std::string& path, const Image& image) {
  if (image.width < 1 || image.height < 1 ||
      image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
    throw Error(ErrorCode::InvalidParameter, "image",
                "write_png: a " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                    " image needs " +
                    std::to_string(std::size_t(std::max(image.width, 0)) *
                                   std::size_t(std::max(image.height, 0)) * 4) +
                    " bytes, has " + std::to_string(image.rgba.size()));
  bool opaque = true;
  for (std::size_t i = 3; i < image.rgba.size() && opaque; i += 4) opaque = image.rgba[i] == 255;
  // RGB when nothing is transparent: a quarter fewer bytes to compress.
  std::vector<std::uint8_t> rgb;
  if (opaque) {
    rgb.reserve(image.rgba.size() / 4 * 3);
    for (std::size_t i = 0; i < image.rgba.size(); i += 4)
      rgb.insert(rgb.end(), image.rgba.begin() + std::ptrdiff_t(i),
                 image.rgba.begin() + std::ptrdiff_t(i + 3));
  }

  // The temporary sits beside the target, so the rename stays on one filesystem.
  const std::filesystem::path target = std::filesystem::absolute(path);
  std::string tmp = (target.parent_path() / (target.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) io_error(path, std::strerror(errno));
  std::FILE* file = ::fdopen(fd, "wb");
  if (!file) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    ::unlink(tmp.c_str());
    io_error(path, why);
  }
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = png_uint_32(image.width);
  png.height = png_uint_32(image.height);
  png.format = opaque ? PNG_FORMAT_RGB : PNG_FORMAT_RGBA;
  const int ok =
      png_image_write_to_stdio(&png, file, 0, opaque ? rgb.data() : image.rgba.data(), 0, nullptr);
  const std::string message = png.message;
  png_image_free(&png);
  const bool flushed = std::fflush(file) == 0;
  const bool closed = std::fclose(file) == 0;
  if (!ok || !flushed || !closed) {
    ::unlink(tmp.c_str());
    io_error(path, ok ? std::string(std::strerror(errno)) : "libpng: " + message);
  }
  // mkstemp makes the file private; a picture is for everyone to read.
  std::error_code ec;
  std::filesystem::permissions(
      tmp,
      std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
          std::filesystem::perms::group_read | std::filesystem::perms::others_read,
      ec);
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    ::unlink(tmp.c_str());
    io_error(path, ec.message());
  }
}

Image read_png(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    const std::string message = png.message;
    png_image_free(&png);
    throw Error(ErrorCode::Io, path, "cannot read '" + path + "' as PNG: " + message);
  }
  png.format = PNG_FORMAT_RGBA;
  Image image;
  image.width = int(png.width);
  image.height = int(png.height);
  image.rgba.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw Error(ErrorCode::Io, path, "cannot read '" + path + "' as PNG: " + message);
  }
  return image;
}

}  // namespace frep::exchange
