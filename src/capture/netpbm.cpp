#include "capture/netpbm.h"

#include <fcntl.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

namespace st {
namespace {

class Fd {
public:
    explicit Fd(int fd) : fd_(fd) {}
    ~Fd() {
        if (fd_ >= 0) ::close(fd_);
    }
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    int get() const { return fd_; }

private:
    int fd_;
};

// Header tokens: magic, width, height, maxval, separated by whitespace and comments.
struct HeaderParser {
    const char* p;
    const char* end;

    void skipSpaceAndComments() {
        while (p < end) {
            if (*p == '#') {
                while (p < end && *p != '\n') ++p;
            } else if (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') {
                ++p;
            } else {
                return;
            }
        }
    }
    bool number(long& value) {
        skipSpaceAndComments();
        if (p >= end || *p < '0' || *p > '9') return false;
        value = 0;
        while (p < end && *p >= '0' && *p <= '9') {
            value = value * 10 + (*p - '0');
            if (value > 1'000'000) return false;
            ++p;
        }
        return true;
    }
};

}  // namespace

int readNetpbmHeader(const std::string& path, NetpbmInfo& info, std::string& error) {
    Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.get() < 0) {
        error = path + ": cannot open (" + std::strerror(errno) + ")";
        return -ENOENT;
    }
    char head[512];
    const ssize_t n = ::read(fd.get(), head, sizeof head);
    if (n < 3 || head[0] != 'P' || (head[1] != '5' && head[1] != '6')) {
        error = path + ": expected a binary PGM (P5) or PPM (P6) header";
        return -EINVAL;
    }
    HeaderParser parser{head + 2, head + n};
    long width = 0, height = 0, maxval = 0;
    if (!parser.number(width) || !parser.number(height) || !parser.number(maxval) ||
        parser.p >= parser.end || width <= 0 || height <= 0) {
        error = path + ": malformed PGM/PPM header (expected width, height and maxval)";
        return -EINVAL;
    }
    if (maxval != 255) {
        error = path + ": maxval " + std::to_string(maxval) + ", expected 255 (8-bit samples)";
        return -EINVAL;
    }
    info.width = int(width);
    info.height = int(height);
    info.format = head[1] == '5' ? PixelFormat::kGrey : PixelFormat::kRgb24;
    info.dataOffset = long(parser.p - head) + 1;  // exactly one whitespace byte follows maxval
    return 0;
}

int readNetpbmPixels(const std::string& path, const NetpbmInfo& info, uint8_t* dst, int stride,
                     std::string& error) {
    Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.get() < 0) {
        error = path + ": cannot open (" + std::strerror(errno) + ")";
        return -ENOENT;
    }
    const size_t rowBytes = size_t(info.width) * size_t(bytesPerPixel(info.format));
    constexpr int kRowsPerCall = 1024;  // IOV_MAX on Linux
    iovec rows[kRowsPerCall];
    off_t offset = info.dataOffset;
    for (int y0 = 0; y0 < info.height; y0 += kRowsPerCall) {
        const int count = std::min(kRowsPerCall, info.height - y0);
        for (int i = 0; i < count; ++i)
            rows[i] = iovec{dst + ptrdiff_t(y0 + i) * stride, rowBytes};
        const size_t want = rowBytes * size_t(count);
        const ssize_t got = ::preadv(fd.get(), rows, count, offset);
        if (got != ssize_t(want)) {
            // A short read of a regular file means it is truncated.
            error = path + ": truncated pixel data (expected " + std::to_string(info.width) +
                    "x" + std::to_string(info.height) + ")";
            return -EIO;
        }
        offset += off_t(want);
    }
    return 0;
}

int writeNetpbm(const std::string& path, const ImageView& image, std::string& error) {
    const bool grey = image.format == PixelFormat::kGrey;
    if (!grey && image.format != PixelFormat::kRgb24 && image.format != PixelFormat::kBgr24) {
        error = path + ": only grey, rgb24 and bgr24 images can be written as PGM/PPM";
        return -EINVAL;
    }
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) {
        error = path + ": cannot create (" + std::strerror(errno) + ")";
        return -EIO;
    }
    std::fprintf(f, "P%c\n%d %d\n255\n", grey ? '5' : '6', image.width, image.height);
    const size_t rowBytes = size_t(image.width) * (grey ? 1 : 3);
    std::vector<uint8_t> row(rowBytes);
    bool ok = true;
    for (int y = 0; y < image.height && ok; ++y) {
        const uint8_t* src = image.row(y);
        if (image.format == PixelFormat::kBgr24) {
            for (int x = 0; x < image.width; ++x) {
                row[3 * x] = src[3 * x + 2];
                row[3 * x + 1] = src[3 * x + 1];
                row[3 * x + 2] = src[3 * x];
            }
            src = row.data();
        }
        ok = std::fwrite(src, 1, rowBytes, f) == rowBytes;
    }
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) {
        error = path + ": write failed";
        return -EIO;
    }
    return 0;
}

}  // namespace st
