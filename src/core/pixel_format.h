#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace st {

// Pixel layouts the cameras deliver and the vision kernels classify natively.
// Values are stable: they appear in recordings and in the status protocol.
enum class PixelFormat : uint8_t {
    kGrey = 0,        // 8-bit luminance (mono / IR markers)
    kRgb24 = 1,       // R, G, B bytes
    kBgr24 = 2,       // B, G, R bytes (OpenCV's order)
    kYuyv = 3,        // packed 4:2:2, Y0 U Y1 V
    kUyvy = 4,        // packed 4:2:2, U Y0 V Y1
    kNv12 = 5,        // planar Y, then interleaved U V at half resolution
    kBayerRggb = 6,   // 8-bit raw Bayer, the 2x2 pattern's top-left first
    kBayerBggr = 7,
    kBayerGrbg = 8,
    kBayerGbrg = 9,
};

inline constexpr int kPixelFormatCount = 10;

constexpr bool isBayer(PixelFormat f) {
    return f == PixelFormat::kBayerRggb || f == PixelFormat::kBayerBggr ||
           f == PixelFormat::kBayerGrbg || f == PixelFormat::kBayerGbrg;
}

constexpr bool isPacked422(PixelFormat f) {
    return f == PixelFormat::kYuyv || f == PixelFormat::kUyvy;
}

// Bytes per pixel in the first plane (NV12: the Y plane).
constexpr int bytesPerPixel(PixelFormat f) {
    switch (f) {
        case PixelFormat::kRgb24:
        case PixelFormat::kBgr24:
            return 3;
        case PixelFormat::kYuyv:
        case PixelFormat::kUyvy:
            return 2;
        default:
            return 1;
    }
}

// Horizontal and vertical alignment a region of interest must keep so that it still
// starts on a whole macropixel (4:2:2 pairs, NV12 chroma rows, Bayer 2x2 cells).
constexpr int xAlignment(PixelFormat f) {
    return (isPacked422(f) || f == PixelFormat::kNv12 || isBayer(f)) ? 2 : 1;
}
constexpr int yAlignment(PixelFormat f) {
    return (f == PixelFormat::kNv12 || isBayer(f)) ? 2 : 1;
}

// V4L2 fourcc of the format (as in linux/videodev2.h), without needing Linux headers.
constexpr uint32_t fourcc(char a, char b, char c, char d) {
    return uint32_t(uint8_t(a)) | uint32_t(uint8_t(b)) << 8 | uint32_t(uint8_t(c)) << 16 |
           uint32_t(uint8_t(d)) << 24;
}
uint32_t v4l2Fourcc(PixelFormat f);
std::optional<PixelFormat> fromV4l2Fourcc(uint32_t code);

// Short lower-case name used in config files and logs: "grey", "rgb24", "bgr24", "yuyv",
// "uyvy", "nv12", "bayer_rggb", "bayer_bggr", "bayer_grbg", "bayer_gbrg".
std::string_view name(PixelFormat f);
std::optional<PixelFormat> parsePixelFormat(std::string_view text);

}  // namespace st
