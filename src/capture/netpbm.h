#pragma once

#include <string>

#include "core/image.h"

namespace st {

// Binary PGM (P5, 8-bit grey) and PPM (P6, 8-bit RGB) files: the one image format
// replay and the recorder handle without OpenCV, which cross builds for the board may
// lack. Reading goes straight into the caller's (padded) rows with one readv() per
// 1024 rows: no allocation, no intermediate copy.
struct NetpbmInfo {
    int width = 0;
    int height = 0;
    PixelFormat format = PixelFormat::kGrey;  // kGrey (P5) or kRgb24 (P6)
    long dataOffset = 0;                      // where the pixels start in the file
};

// 0; -ENOENT: cannot open; -EINVAL: not an 8-bit binary P5/P6 file. `error` (set only
// on failure) names the file and what was expected.
[[nodiscard]] int readNetpbmHeader(const std::string& path, NetpbmInfo& info, std::string& error);

// Reads the pixels of a file whose header was read (or is known to match `info`) into
// rows `stride` bytes apart. -EIO on a short or unreadable file.
[[nodiscard]] int readNetpbmPixels(const std::string& path, const NetpbmInfo& info, uint8_t* dst,
                                   int stride, std::string& error);

// Writes kGrey as P5 and kRgb24 / kBgr24 as P6 (BGR is swapped to RGB). -EINVAL for
// other formats, -EIO when the file cannot be written.
[[nodiscard]] int writeNetpbm(const std::string& path, const ImageView& image, std::string& error);

}  // namespace st
