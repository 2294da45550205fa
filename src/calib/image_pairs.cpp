#include "calib/image_pairs.h"

#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "stereo/file_storage.h"

namespace st {
namespace fs = std::filesystem;

namespace {

std::vector<uint8_t> readGzip(const std::string& path) {
    gzFile f = gzopen(path.c_str(), "rb");
    if (!f) throw std::runtime_error(path + ": cannot open");
    std::vector<uint8_t> out;
    uint8_t buf[1 << 16];
    int n;
    while ((n = gzread(f, buf, sizeof buf)) > 0) out.insert(out.end(), buf, buf + n);
    int err = 0;
    const char* msg = gzerror(f, &err);
    const std::string reason = err < 0 ? msg : "";
    gzclose(f);
    if (n < 0 || !reason.empty()) throw std::runtime_error(path + ": gzip error: " + reason);
    return out;
}

bool isImageName(const fs::path& p) {
    std::string ext = p.extension().string();
    if (ext == ".gz") ext = p.stem().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp" || ext == ".pgm" ||
           ext == ".ppm" || ext == ".tif" || ext == ".tiff";
}

}  // namespace

std::vector<uint8_t> readImageFile(const std::string& path, std::string* source) {
    auto gzipped = [](const std::string& p) { return p.size() > 3 && p.compare(p.size() - 3, 3, ".gz") == 0; };
    std::string from = path;
    if (!fs::exists(from)) {
        if (gzipped(path) || !fs::exists(path + ".gz"))
            throw std::runtime_error(path + ": no such image" + (gzipped(path) ? "" : " (nor " + path + ".gz)"));
        from = path + ".gz";
    }
    if (source) *source = from;
    if (gzipped(from)) return readGzip(from);
    std::ifstream in(from, std::ios::binary);
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) throw std::runtime_error(from + ": read error");
    return bytes;
}

cv::Mat loadGreyImage(const std::string& path) {
    std::string source;
    const std::vector<uint8_t> bytes = readImageFile(path, &source);
    const cv::Mat img = bytes.empty() ? cv::Mat() : cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
    if (img.empty()) throw std::runtime_error(source + ": not a readable image");
    return img;
}

std::vector<ImagePair> imagePairsFromList(const std::string& listPath) {
    const FsDocument doc = readFileStorage(listPath);
    if (doc.root.items.empty() || doc.root.items[0].kind != FsNode::Kind::kSeq)
        doc.fail(doc.root.items.empty() ? doc.root : doc.root.items[0],
                 doc.root.keys.empty() ? "" : doc.root.keys[0],
                 "expected a sequence of image names (left and right alternating)");
    const FsNode& list = doc.root.items[0];
    if (list.items.size() % 2 != 0)
        doc.fail(list, doc.root.keys[0],
                 "holds " + std::to_string(list.items.size()) +
                     " names: left and right must alternate, so the count must be even");
    const fs::path base = fs::path(listPath).parent_path();
    std::vector<ImagePair> pairs;
    for (size_t i = 0; i < list.items.size(); i += 2) {
        std::string names[2];
        for (int k = 0; k < 2; ++k) {
            const FsNode& n = list.items[i + k];
            if (n.kind != FsNode::Kind::kString && !n.isNumber())
                doc.fail(n, doc.root.keys[0], "every element must be an image file name");
            const fs::path p(n.text);
            names[k] = (p.is_absolute() ? p : base / p).string();
        }
        pairs.push_back({names[0], names[1]});
    }
    return pairs;
}

std::vector<ImagePair> imagePairsFromFolder(const std::string& folder) {
    if (!fs::is_directory(folder)) throw std::runtime_error(folder + ": not a folder");
    std::vector<ImagePair> pairs;
    const fs::path l = fs::path(folder) / "left", r = fs::path(folder) / "right";
    if (fs::is_directory(l) && fs::is_directory(r)) {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(l))
            if (isImageName(e.path())) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        for (const std::string& n : names) {
            if (!fs::exists(r / n)) throw std::runtime_error((r / n).string() + ": missing (its left image exists)");
            pairs.push_back({(l / n).string(), (r / n).string()});
        }
    } else {
        std::map<std::string, std::string> left, right;
        for (const auto& e : fs::directory_iterator(folder)) {
            const std::string n = e.path().filename().string();
            if (!isImageName(e.path())) continue;
            if (n.rfind("left", 0) == 0) left[n.substr(4)] = e.path().string();
            if (n.rfind("right", 0) == 0) right[n.substr(5)] = e.path().string();
        }
        for (const auto& [suffix, path] : left) {
            auto it = right.find(suffix);
            if (it != right.end()) pairs.push_back({path, it->second});
        }
        // Unmatched images are not silently dropped: the user asked for them.
        for (const auto& [suffix, path] : left)
            if (!right.count(suffix)) throw std::runtime_error(path + ": no matching right" + suffix);
        for (const auto& [suffix, path] : right)
            if (!left.count(suffix)) throw std::runtime_error(path + ": no matching left" + suffix);
    }
    if (pairs.empty())
        throw std::runtime_error(folder + ": no image pairs (expected leftNN/rightNN files or left/ and right/ folders)");
    return pairs;
}

}  // namespace st
