#pragma once

#include <cstddef>
#include <cstdint>

#include "core/image.h"

namespace st {

// MJPEG frames from USB cameras decoded with libjpeg-turbo (TurboJPEG API) straight
// into an RGB24 image allocated once at configuration. Not thread-safe: one decoder per
// camera thread. libjpeg keeps its own small per-image working memory; the pixels are
// never copied or allocated per frame here.
class JpegDecoder {
public:
    JpegDecoder();
    ~JpegDecoder();
    JpegDecoder(const JpegDecoder&) = delete;
    JpegDecoder& operator=(const JpegDecoder&) = delete;

    // Decodes one JPEG (a camera's MJPEG frame, which may lack the Huffman tables: the
    // library supplies the standard ones) into `out`, whose size must match the
    // picture's. 0, -EBADMSG corrupt or truncated data, -EINVAL size mismatch (or
    // `out` not RGB24), -ENOMEM the library could not start.
    [[nodiscard]] int decode(const uint8_t* jpeg, size_t size, Image& out);

    // Width and height from the header without decoding. 0 or -EBADMSG.
    [[nodiscard]] int peekSize(const uint8_t* jpeg, size_t size, int& width, int& height);

private:
    void* handle_ = nullptr;  // tjhandle
};

}  // namespace st
