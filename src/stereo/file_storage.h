#pragma once

// A reader and writer for the subset of OpenCV's FileStorage formats (YAML 1.0 as OpenCV
// writes it, and XML) that calibration files use: maps, sequences, numbers, strings and
// !!opencv-matrix / type_id="opencv-matrix" nodes.
//
// Why our own instead of cv::FileStorage: the daemon loads calibration on ARM boards
// whose builds leave OpenCV out (its arm64 -dev packages pull ~500 packages), and a bad
// file must be refused with the file, line and key at fault, which cv::FileStorage does
// not report. The test tree checks it against cv::FileStorage in both directions.

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace st {

// A file that cannot be used. what() reads "FILE:LINE: key 'KEY': REASON" (line and key
// are left out where they do not apply); the parts are available separately.
class FileFormatError : public std::runtime_error {
public:
    FileFormatError(std::string file, int line, std::string key, std::string reason);
    const std::string& file() const { return file_; }
    int line() const { return line_; }  // 1-based, 0 when not tied to a line
    const std::string& key() const { return key_; }
    const std::string& reason() const { return reason_; }

private:
    std::string file_;
    int line_;
    std::string key_;
    std::string reason_;
};

enum class StorageFormat { kYaml, kXml };

struct FsNode {
    enum class Kind { kNone, kInt, kReal, kString, kSeq, kMap };
    Kind kind = Kind::kNone;
    int line = 0;             // where the node starts in its file
    std::string text;         // scalars: the value as written (strings without quotes)
    std::string typeId;       // "opencv-matrix" for matrix nodes, else empty
    int64_t integer = 0;      // kInt
    double real = 0;          // kInt and kReal
    std::vector<FsNode> items;       // kSeq elements, kMap values in file order
    std::vector<std::string> keys;   // kMap: keys[i] names items[i]

    bool isNumber() const { return kind == Kind::kInt || kind == Kind::kReal; }
    bool isMap() const { return kind == Kind::kMap; }
    // The value under `key` in a map, or nullptr.
    const FsNode* find(std::string_view key) const;
};

// Typed scalar from the text of an unquoted value, the way OpenCV classifies it:
// integers, reals (including .nan / .inf spellings), or else a string.
FsNode scalarNode(std::string text, int line, bool quoted);

struct FsDocument {
    std::string file;  // name used in error messages
    StorageFormat format = StorageFormat::kYaml;
    FsNode root;       // always a map

    // Error helpers that name this file.
    [[noreturn]] void fail(const FsNode& at, std::string_view key, std::string reason) const;
    [[noreturn]] void fail(std::string_view key, std::string reason) const;
};

// Parses `text`; the format is taken from its first bytes ("<?xml"/"<opencv_storage>" is
// XML, otherwise YAML). Throws FileFormatError naming `fileName` and the line.
FsDocument parseFileStorage(std::string_view text, std::string fileName);

// Reads and parses a file. Throws FileFormatError when it cannot be read, is empty,
// is gzip-compressed (not supported here: decompress it first) or malformed.
FsDocument readFileStorage(const std::string& path);

// A single-channel matrix as stored (row-major); `depth` is OpenCV's dt letter.
struct FsMatrix {
    int rows = 0;
    int cols = 0;
    char depth = 'd';
    std::vector<double> data;
    int line = 0;
};

// The matrix under `node` (an !!opencv-matrix, or a plain sequence of numbers read as a
// column, or a sequence of equal-length number sequences read as rows). Throws naming
// `key` when it is anything else, dt is unsupported or data has the wrong count.
FsMatrix toMatrix(const FsDocument& doc, const FsNode& node, std::string_view key);

// Writes the same subset in OpenCV's own layout, so that cv::FileStorage reads it and
// numbers survive exactly (17 significant digits).
class FileStorageWriter {
public:
    explicit FileStorageWriter(StorageFormat format);

    void comment(std::string_view text);
    void integer(std::string_view key, int64_t value);
    void real(std::string_view key, double value);
    void string(std::string_view key, std::string_view value);
    void matrix(std::string_view key, int rows, int cols, std::span<const double> data);

    // The finished document.
    std::string finish();

private:
    static void checkKey(std::string_view key);
    void openKey(std::string_view key);
    StorageFormat format_;
    std::string out_;
};

// OpenCV's spelling of a double: integers as "3.", others "%.16e", .Nan/.Inf/-.Inf.
std::string formatReal(double value);

// Writes `content` to `path` through a temporary file and rename, so that a reader never
// sees half a file. Throws FileFormatError with the system's reason.
void writeFileAtomically(const std::string& path, std::string_view content);

// Format from the name: .xml → XML, .yml/.yaml → YAML; else throws.
StorageFormat storageFormatFromName(const std::string& path);

}  // namespace st
