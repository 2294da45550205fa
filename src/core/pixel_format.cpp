#include "core/pixel_format.h"

#include <array>

namespace st {
namespace {

struct FormatInfo {
    PixelFormat format;
    std::string_view name;
    uint32_t v4l2;
};

constexpr std::array<FormatInfo, kPixelFormatCount> kFormats{{
    {PixelFormat::kGrey, "grey", fourcc('G', 'R', 'E', 'Y')},
    {PixelFormat::kRgb24, "rgb24", fourcc('R', 'G', 'B', '3')},
    {PixelFormat::kBgr24, "bgr24", fourcc('B', 'G', 'R', '3')},
    {PixelFormat::kYuyv, "yuyv", fourcc('Y', 'U', 'Y', 'V')},
    {PixelFormat::kUyvy, "uyvy", fourcc('U', 'Y', 'V', 'Y')},
    {PixelFormat::kNv12, "nv12", fourcc('N', 'V', '1', '2')},
    {PixelFormat::kBayerRggb, "bayer_rggb", fourcc('R', 'G', 'G', 'B')},
    {PixelFormat::kBayerBggr, "bayer_bggr", fourcc('B', 'A', '8', '1')},
    {PixelFormat::kBayerGrbg, "bayer_grbg", fourcc('G', 'R', 'B', 'G')},
    {PixelFormat::kBayerGbrg, "bayer_gbrg", fourcc('G', 'B', 'R', 'G')},
}};

const FormatInfo& info(PixelFormat f) { return kFormats[static_cast<size_t>(f)]; }

}  // namespace

uint32_t v4l2Fourcc(PixelFormat f) { return info(f).v4l2; }

std::optional<PixelFormat> fromV4l2Fourcc(uint32_t code) {
    for (const auto& f : kFormats)
        if (f.v4l2 == code) return f.format;
    return std::nullopt;
}

std::string_view name(PixelFormat f) { return info(f).name; }

std::optional<PixelFormat> parsePixelFormat(std::string_view text) {
    for (const auto& f : kFormats)
        if (f.name == text) return f.format;
    return std::nullopt;
}

}  // namespace st
