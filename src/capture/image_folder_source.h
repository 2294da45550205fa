#pragma once

#include <memory>
#include <string>
#include <vector>

#include "capture/replay_source.h"

namespace st {

// Replays the images of a folder in natural name order ("f2" before "f10"), e.g. one
// camera's side of a recording or of a rendered scenario. All images must share the
// first one's size and pixel format; one that does not is skipped and counted.
class ImageFolderSource : public ReplaySource {
public:
    // `pattern`: shell wildcard the file names must match (fnmatch), e.g. "left*.png";
    // empty: every file with an extension this build can decode.
    ImageFolderSource(std::string folder, std::string pattern, const ReplayOptions& options);
    ~ImageFolderSource() override;

    // The files in replay order, known after start().
    const std::vector<std::string>& files() const { return files_; }

protected:
    int openMedia(ImageFileInfo& format, std::string& error) override;
    void closeMedia() override {}
    int readNext(Image& into, MediaPosition& position, std::string& error) override;
    int rewind(std::string&) override {
        index_ = 0;
        return 0;
    }
    int frameCountHint() const override { return int(files_.size()); }

private:
    std::string folder_;
    std::string pattern_;
    std::vector<std::string> files_;
    size_t index_ = 0;
    ImageFileInfo format_;
    std::unique_ptr<ImageFileDecoder> decoder_;
};

// Natural order of file names: runs of digits compare by value, the rest bytewise.
bool naturalLess(const std::string& a, const std::string& b);

}  // namespace st
