#pragma once

// Where calibration image pairs come from: a list file like OpenCV's stereo_calib.xml,
// or a folder. Images may be gzip-compressed (Debian ships some sample data as .gz).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace st {

struct ImagePair {
    std::string left;
    std::string right;
};

// A FileStorage (YAML/XML) file whose first top-level node is a sequence of image names,
// left and right alternating (stereo_calib.xml). Relative names are taken relative to
// the list's folder. Throws FileFormatError (odd count, not a sequence, ...).
std::vector<ImagePair> imagePairsFromList(const std::string& listPath);

// A folder holding left*/right* files with the same remainder of the name
// (left01.jpg + right01.jpg), or sub-folders left/ and right/ holding equal names.
// Throws std::runtime_error naming what is unmatched or missing.
std::vector<ImagePair> imagePairsFromFolder(const std::string& folder);

// The bytes of an image file as stored (decompressed when it is only there as .gz).
std::vector<uint8_t> readImageFile(const std::string& path, std::string* source = nullptr);

// 8-bit grey image from a file; "name" falls back to "name.gz" when only that exists.
// Throws std::runtime_error naming the file when it cannot be read or decoded.
cv::Mat loadGreyImage(const std::string& path);

}  // namespace st
