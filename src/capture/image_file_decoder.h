#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "core/image.h"

namespace st {

struct ImageFileInfo {
    int width = 0;
    int height = 0;
    PixelFormat format = PixelFormat::kGrey;
};

// Decodes still images for replay. Binary PGM/PPM are read by our own code (no
// allocation per frame); where the build has OpenCV, every format imgcodecs knows
// (PNG, JPEG, BMP, TIFF, ...) is decoded with cv::imdecode straight into the
// destination rows (the decoder's own working memory is allocated per image - this
// is replay, not a live camera path). Grey files give kGrey, colour files kBgr24
// (OpenCV's order) or, for PPM, kRgb24.
class ImageFileDecoder {
public:
    virtual ~ImageFileDecoder() = default;

    // Reads enough of the file to tell its size and pixel format.
    // 0; -ENOENT: cannot open; -EINVAL: not a decodable image; -ENOTSUP: a format this
    // build cannot decode. `error` names the file and what was expected.
    [[nodiscard]] virtual int probe(const std::string& path, ImageFileInfo& info,
                                    std::string& error) = 0;

    // Decodes into `into`, an image allocated for `expected`. -EINVAL when the file's
    // size or format differs from `expected`; other codes as probe().
    [[nodiscard]] virtual int decode(const std::string& path, const ImageFileInfo& expected,
                                     Image& into, std::string& error) = 0;
};

std::unique_ptr<ImageFileDecoder> makeImageFileDecoder();

// Whether a file name has an extension this build's decoder handles.
bool isDecodableImageName(std::string_view fileName);

}  // namespace st
