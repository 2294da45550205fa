#include "capture/image_file_decoder.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <vector>

#include "capture/netpbm.h"

#ifdef STEREOTRACK_REPLAY_OPENCV
#include <opencv2/imgcodecs.hpp>
#endif

namespace st {
namespace {

std::string lowerExtension(std::string_view name) {
    const size_t dot = name.rfind('.');
    if (dot == std::string_view::npos) return {};
    std::string ext(name.substr(dot + 1));
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

bool isNetpbmName(std::string_view name) {
    const std::string ext = lowerExtension(name);
    return ext == "pgm" || ext == "ppm" || ext == "pnm";
}

std::string sizeText(int w, int h, PixelFormat f) {
    return std::to_string(w) + "x" + std::to_string(h) + " " + std::string(name(f));
}

int checkSame(const std::string& path, const ImageFileInfo& got, const ImageFileInfo& expected,
              std::string& error) {
    if (got.width == expected.width && got.height == expected.height &&
        got.format == expected.format)
        return 0;
    error = path + ": image is " + sizeText(got.width, got.height, got.format) +
            ", expected " + sizeText(expected.width, expected.height, expected.format) +
            " like the first image of the sequence";
    return -EINVAL;
}

class Decoder : public ImageFileDecoder {
public:
    int probe(const std::string& path, ImageFileInfo& info, std::string& error) override {
        if (isNetpbmName(path)) {
            NetpbmInfo n;
            const int rc = readNetpbmHeader(path, n, error);
            if (rc == 0) info = ImageFileInfo{n.width, n.height, n.format};
            return rc;
        }
#ifdef STEREOTRACK_REPLAY_OPENCV
        int rc = readFile(path, error);
        if (rc < 0) return rc;
        const cv::Mat img = cv::imdecode(cv::Mat(1, int(bytes_.size()), CV_8U, bytes_.data()),
                                         cv::IMREAD_UNCHANGED);
        if (img.empty()) {
            error = path + ": not an image OpenCV can decode";
            return -EINVAL;
        }
        info.width = img.cols;
        info.height = img.rows;
        info.format = img.channels() == 1 ? PixelFormat::kGrey : PixelFormat::kBgr24;
        return 0;
#else
        error = path + ": only binary PGM/PPM images can be replayed in a build without OpenCV";
        return -ENOTSUP;
#endif
    }

    int decode(const std::string& path, const ImageFileInfo& expected, Image& into,
               std::string& error) override {
        if (isNetpbmName(path)) {
            NetpbmInfo n;
            int rc = readNetpbmHeader(path, n, error);
            if (rc < 0) return rc;
            rc = checkSame(path, ImageFileInfo{n.width, n.height, n.format}, expected, error);
            if (rc < 0) return rc;
            return readNetpbmPixels(path, n, into.mutableData(), into.stride(), error);
        }
#ifdef STEREOTRACK_REPLAY_OPENCV
        int rc = readFile(path, error);
        if (rc < 0) return rc;
        if (expected.format != PixelFormat::kGrey && expected.format != PixelFormat::kBgr24) {
            error = path + ": OpenCV decodes to grey or bgr24, the sequence is " +
                    std::string(name(expected.format));
            return -EINVAL;
        }
        const bool grey = expected.format == PixelFormat::kGrey;
        cv::Mat dst(into.height(), into.width(), grey ? CV_8UC1 : CV_8UC3, into.mutableData(),
                    size_t(into.stride()));
        const cv::Mat result = cv::imdecode(
            cv::Mat(1, int(bytes_.size()), CV_8U, bytes_.data()),
            grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR, &dst);
        if (result.empty()) {
            error = path + ": not an image OpenCV can decode";
            return -EINVAL;
        }
        rc = checkSame(path, ImageFileInfo{result.cols, result.rows, expected.format}, expected,
                       error);
        if (rc < 0) return rc;
        // imdecode keeps a destination of the right size and type, so the pixels are
        // already in place; copy only if it ever chose to reallocate.
        if (result.data != into.mutableData()) result.copyTo(dst);
        return 0;
#else
        (void)expected;
        (void)into;
        error = path + ": only binary PGM/PPM images can be replayed in a build without OpenCV";
        return -ENOTSUP;
#endif
    }

private:
#ifdef STEREOTRACK_REPLAY_OPENCV
    // Whole file into bytes_, which only ever grows (no allocation once it fits).
    int readFile(const std::string& path, std::string& error) {
        const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) {
            error = path + ": cannot open (" + std::strerror(errno) + ")";
            return -ENOENT;
        }
        struct stat st {};
        int rc = 0;
        if (::fstat(fd, &st) != 0 || st.st_size <= 0) {
            error = path + ": empty or unreadable file";
            rc = -EINVAL;
        } else {
            bytes_.resize(size_t(st.st_size));
            size_t done = 0;
            while (done < bytes_.size()) {
                const ssize_t n = ::read(fd, bytes_.data() + done, bytes_.size() - done);
                if (n <= 0) break;
                done += size_t(n);
            }
            if (done != bytes_.size()) {
                error = path + ": short read";
                rc = -EIO;
            }
        }
        ::close(fd);
        return rc;
    }
    std::vector<uint8_t> bytes_;
#endif
};

}  // namespace

std::unique_ptr<ImageFileDecoder> makeImageFileDecoder() { return std::make_unique<Decoder>(); }

bool isDecodableImageName(std::string_view fileName) {
    if (isNetpbmName(fileName)) return true;
#ifdef STEREOTRACK_REPLAY_OPENCV
    static constexpr std::string_view kExtensions[] = {"png", "jpg", "jpeg", "bmp", "tif",
                                                       "tiff", "webp", "jp2", "exr", "hdr"};
    const std::string ext = lowerExtension(fileName);
    return std::find(std::begin(kExtensions), std::end(kExtensions), ext) != std::end(kExtensions);
#else
    return false;
#endif
}

}  // namespace st
