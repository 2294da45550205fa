#pragma once

#include <stdlib.h>

#include <filesystem>
#include <string>

#include "capture/netpbm.h"
#include "core/image.h"

namespace st::testing {

// A fresh folder under $TMPDIR (or /tmp), removed with everything in it at the end.
class TempFolder {
public:
    TempFolder() {
        const char* base = std::getenv("TMPDIR");
        std::string pattern = std::string(base ? base : "/tmp") + "/stereotrack-replay-XXXXXX";
        path_ = mkdtemp(pattern.data()) ? pattern : std::string();
    }
    ~TempFolder() {
        std::error_code ec;
        if (!path_.empty()) std::filesystem::remove_all(path_, ec);
    }
    TempFolder(const TempFolder&) = delete;
    TempFolder& operator=(const TempFolder&) = delete;

    const std::string& path() const { return path_; }
    std::string operator/(const std::string& name) const { return path_ + "/" + name; }
    std::string subfolder(const std::string& name) const {
        std::filesystem::create_directories(path_ + "/" + name);
        return path_ + "/" + name;
    }

private:
    std::string path_;
};

// An image whose every byte tells where it is and which frame it belongs to, so that
// a replayed frame can be checked pixel by pixel.
inline uint8_t patternByte(int frame, int x, int y, int c) {
    return uint8_t(frame * 37 + x * 3 + y * 11 + c * 101);
}

inline Image patternImage(int frame, int width, int height, PixelFormat format) {
    Image img(width, height, format);
    const int channels = bytesPerPixel(format);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < channels; ++c)
                img.mutableRow(y)[x * channels + c] = patternByte(frame, x, y, c);
    return img;
}

// Whether `view` holds patternImage(frame, ...) (in its own format).
inline bool holdsPattern(const ImageView& view, int frame, int xOffset = 0) {
    const int channels = bytesPerPixel(view.format);
    for (int y = 0; y < view.height; ++y)
        for (int x = 0; x < view.width; ++x)
            for (int c = 0; c < channels; ++c)
                if (view.row(y)[x * channels + c] != patternByte(frame, x + xOffset, y, c))
                    return false;
    return true;
}

inline void writePatternFile(const std::string& path, int frame, int width, int height,
                             PixelFormat format) {
    std::string error;
    if (writeNetpbm(path, patternImage(frame, width, height, format).view(), error) != 0)
        throw std::runtime_error(error);
}

}  // namespace st::testing
