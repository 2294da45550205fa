#include "capture/image_folder_source.h"

#include <fnmatch.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <system_error>

namespace st {

bool naturalLess(const std::string& a, const std::string& b) {
    size_t i = 0, j = 0;
    auto digit = [](char c) { return c >= '0' && c <= '9'; };
    while (i < a.size() && j < b.size()) {
        if (digit(a[i]) && digit(b[j])) {
            size_t i1 = i, j1 = j;
            while (i1 < a.size() && a[i1] == '0') ++i1;
            while (j1 < b.size() && b[j1] == '0') ++j1;
            size_t i2 = i1, j2 = j1;
            while (i2 < a.size() && digit(a[i2])) ++i2;
            while (j2 < b.size() && digit(b[j2])) ++j2;
            if (i2 - i1 != j2 - j1) return i2 - i1 < j2 - j1;
            const int c = a.compare(i1, i2 - i1, b, j1, j2 - j1);
            if (c != 0) return c < 0;
            if (i2 - i != j2 - j) return i2 - i < j2 - j;  // fewer leading zeros first
            i = i2;
            j = j2;
        } else {
            if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
            ++i;
            ++j;
        }
    }
    return a.size() - i < b.size() - j;
}

ImageFolderSource::ImageFolderSource(std::string folder, std::string pattern,
                                     const ReplayOptions& options)
    : ReplaySource("images:" + folder + (pattern.empty() ? "" : "/" + pattern), options),
      folder_(std::move(folder)),
      pattern_(std::move(pattern)),
      decoder_(makeImageFileDecoder()) {}

ImageFolderSource::~ImageFolderSource() = default;

int ImageFolderSource::openMedia(ImageFileInfo& format, std::string& error) {
    namespace fs = std::filesystem;
    files_.clear();
    index_ = 0;
    std::error_code ec;
    if (!fs::is_directory(folder_, ec)) {
        error = folder_ + ": not a folder (expected a folder of images)";
        return -ENOENT;
    }
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(folder_, ec)) {
        if (!e.is_regular_file(ec)) continue;
        const std::string file = e.path().filename().string();
        const bool wanted = pattern_.empty() ? isDecodableImageName(file)
                                             : fnmatch(pattern_.c_str(), file.c_str(), 0) == 0;
        if (wanted) names.push_back(file);
    }
    if (ec) {
        error = folder_ + ": cannot list (" + ec.message() + ")";
        return -ENOENT;
    }
    if (names.empty()) {
        error = folder_ + ": no image files" +
                (pattern_.empty() ? std::string(" with a known extension")
                                  : " matching \"" + pattern_ + "\"");
        return -ENOENT;
    }
    std::sort(names.begin(), names.end(), naturalLess);
    for (const std::string& n : names) files_.push_back((fs::path(folder_) / n).string());
    const int rc = decoder_->probe(files_.front(), format_, error);
    if (rc < 0) return rc;
    format = format_;
    return 0;
}

int ImageFolderSource::readNext(Image& into, MediaPosition& position, std::string& error) {
    if (index_ >= files_.size()) return -EPIPE;
    position.index = int64_t(index_);
    position.recordedNs = -1;  // folders carry no timestamps: the configured rate applies
    return decoder_->decode(files_[index_++], format_, into, error);
}

}  // namespace st
