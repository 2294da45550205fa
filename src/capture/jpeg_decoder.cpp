#include "capture/jpeg_decoder.h"

#include <turbojpeg.h>

#include <cerrno>

namespace st {

JpegDecoder::JpegDecoder() : handle_(tjInitDecompress()) {}

JpegDecoder::~JpegDecoder() {
    if (handle_) tjDestroy(handle_);
}

int JpegDecoder::peekSize(const uint8_t* jpeg, size_t size, int& width, int& height) {
    if (!handle_) return -ENOMEM;
    int subsamp = 0, colorspace = 0;
    if (size == 0 || tjDecompressHeader3(handle_, jpeg, static_cast<unsigned long>(size), &width,
                                         &height, &subsamp, &colorspace) != 0)
        return -EBADMSG;
    return 0;
}

namespace {

// A frame cut short (lost USB packets) decodes with only a warning from libjpeg and a
// grey lower part; the end-of-image marker tells. Cameras may pad after it.
bool hasEndOfImage(const uint8_t* jpeg, size_t size) {
    const size_t stop = size > 4096 ? size - 4096 : 0;
    for (size_t i = size; i-- > stop + 1;)
        if (jpeg[i - 1] == 0xff && jpeg[i] == 0xd9) return true;
    return false;
}

}  // namespace

int JpegDecoder::decode(const uint8_t* jpeg, size_t size, Image& out) {
    if (!handle_) return -ENOMEM;
    if (size < 4 || !hasEndOfImage(jpeg, size)) return -EBADMSG;
    int width = 0, height = 0;
    if (const int r = peekSize(jpeg, size, width, height); r < 0) return r;
    if (out.format() != PixelFormat::kRgb24 || width != out.width() || height != out.height())
        return -EINVAL;
    // TJFLAG_FASTDCT: the integer IDCT's error (a level or two) is far below what
    // colour classification resolves, at a measurable speed gain on ARM.
    const int r = tjDecompress2(handle_, jpeg, static_cast<unsigned long>(size), out.mutableData(),
                                width, out.stride(), height, TJPF_RGB, TJFLAG_FASTDCT);
    // a warning (e.g. extraneous bytes after EOI, common in MJPEG) still gives the image
    if (r != 0 && tjGetErrorCode(handle_) != TJERR_WARNING) return -EBADMSG;
    return 0;
}

}  // namespace st
