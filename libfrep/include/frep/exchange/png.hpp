// SPDX-License-Identifier: MIT
// PNG files of pictures (frep/exchange/render.hpp): written through a temporary file renamed at
// the end, read back for checks. libpng stays inside src/exchange/render/png.cpp.
#pragma once

#include <string>

#include "frep/exchange/render.hpp"

namespace frep::exchange {

/// Writes `image` to `path` as an 8-bit PNG: RGB when every pixel is opaque, else RGBA. The
/// bytes go to a temporary file in the same folder, renamed to `path` at the end, so a failed
/// write leaves no file. Throws Error(InvalidParameter) for an image whose size does not match
/// its pixels, Error(Io) naming the path when it cannot be written.
void write_png(const std::string& path, const Image& image);

/// Reads a PNG file as 8-bit RGBA (any PNG colour type is converted). Throws Error(Io) naming
/// the path when it cannot be read or is not a PNG.
Image read_png(const std::string& path);

}  // namespace frep::exchange
