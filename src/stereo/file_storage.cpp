#include "stereo/file_storage.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "stereo/file_storage_parsers.h"

namespace st {
namespace {

std::string composeMessage(const std::string& file, int line, const std::string& key,
                           const std::string& reason) {
    // Appends only: GCC 12 at -O3 warns falsely (-Wrestrict) on "literal" + std::string.
    std::string m = file;
    if (line > 0) m.append(":").append(std::to_string(line));
    m.append(": ");
    if (!key.empty()) m.append("key '").append(key).append("': ");
    return m.append(reason);
}

bool startsNumber(std::string_view t) {
    if (t.empty()) return false;
    auto digit = [](char c) { return c >= '0' && c <= '9'; };
    if (digit(t[0])) return true;
    if (t.size() < 2) return false;
    if (t[0] == '+' || t[0] == '-') return digit(t[1]) || t[1] == '.';
    return t[0] == '.' && digit(t[1]);
}

// OpenCV's spellings of the special reals (it writes .Nan, .Inf, -.Inf).
bool parseSpecialReal(std::string_view t, double& out) {
    std::string lower;
    for (char c : t) lower += char(std::tolower(static_cast<unsigned char>(c)));
    if (lower == ".nan") {
        out = std::numeric_limits<double>::quiet_NaN();
        return true;
    }
    if (lower == ".inf" || lower == "+.inf") {
        out = std::numeric_limits<double>::infinity();
        return true;
    }
    if (lower == "-.inf") {
        out = -std::numeric_limits<double>::infinity();
        return true;
    }
    return false;
}

const char* nodeKindName(const FsNode& n) {
    switch (n.kind) {
        case FsNode::Kind::kNone: return "nothing";
        case FsNode::Kind::kInt: return "an integer";
        case FsNode::Kind::kReal: return "a real number";
        case FsNode::Kind::kString: return "a string";
        case FsNode::Kind::kSeq: return "a sequence";
        case FsNode::Kind::kMap: return "a map";
    }
    return "?";
}

bool validKey(std::string_view key) {
    if (key.empty()) return false;
    auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
    if (!alpha(key[0])) return false;
    for (char c : key)
        if (!alpha(c) && !(c >= '0' && c <= '9') && c != '-') return false;
    return true;
}

std::string xmlEscape(std::string_view s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

std::string yamlQuote(std::string_view s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

}  // namespace

FileFormatError::FileFormatError(std::string file, int line, std::string key, std::string reason)
    : std::runtime_error(composeMessage(file, line, key, reason)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      reason_(std::move(reason)) {}

const FsNode* FsNode::find(std::string_view key) const {
    if (kind != Kind::kMap) return nullptr;
    for (size_t i = 0; i < keys.size(); ++i)
        if (keys[i] == key) return &items[i];
    return nullptr;
}

FsNode scalarNode(std::string text, int line, bool quoted) {
    FsNode n;
    n.line = line;
    n.kind = FsNode::Kind::kString;
    if (!quoted) {
        double special;
        if (parseSpecialReal(text, special)) {
            n.kind = FsNode::Kind::kReal;
            n.real = special;
        } else if (startsNumber(text)) {
            std::string_view t = text;
            if (t[0] == '+') t.remove_prefix(1);
            const char* end = t.data() + t.size();
            int64_t iv;
            auto ri = std::from_chars(t.data(), end, iv);
            if (ri.ec == std::errc() && ri.ptr == end) {
                n.kind = FsNode::Kind::kInt;
                n.integer = iv;
                n.real = double(iv);
            } else {
                double dv;
                auto rd = std::from_chars(t.data(), end, dv);
                // Out-of-range literals (1e999) come back as result_out_of_range: they are
                // numbers all the same and must reach validation as non-finite, not as text.
                if (rd.ptr == end && rd.ec == std::errc()) {
                    n.kind = FsNode::Kind::kReal;
                    n.real = dv;
                } else if (rd.ptr == end && rd.ec == std::errc::result_out_of_range) {
                    n.kind = FsNode::Kind::kReal;
                    n.real = std::strtod(std::string(t).c_str(), nullptr);
                }
            }
        }
    }
    n.text = std::move(text);
    return n;
}

void FsDocument::fail(const FsNode& at, std::string_view key, std::string reason) const {
    throw FileFormatError(file, at.line, std::string(key), std::move(reason));
}

void FsDocument::fail(std::string_view key, std::string reason) const {
    throw FileFormatError(file, 0, std::string(key), std::move(reason));
}

namespace detail {
void addMapEntry(FsNode& map, std::string key, FsNode value, const std::string& file) {
    for (size_t i = 0; i < map.keys.size(); ++i)
        if (map.keys[i] == key)
            throw FileFormatError(file, value.line, key,
                                  "duplicate key (first defined at line " +
                                      std::to_string(map.items[i].line) + ")");
    map.keys.push_back(std::move(key));
    map.items.push_back(std::move(value));
}
}  // namespace detail

FsDocument parseFileStorage(std::string_view text, std::string fileName) {
    FsDocument doc;
    doc.file = std::move(fileName);
    size_t i = 0;
    if (text.substr(0, 3) == "\xEF\xBB\xBF") i = 3;  // UTF-8 byte-order mark
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n'))
        ++i;
    if (i == text.size()) throw FileFormatError(doc.file, 0, "", "file is empty");
    if (text[i] == '<') {
        doc.format = StorageFormat::kXml;
        doc.root = detail::parseXml(text, doc.file);
    } else {
        doc.format = StorageFormat::kYaml;
        doc.root = detail::parseYaml(text, doc.file);
    }
    return doc;
}

FsDocument readFileStorage(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FileFormatError(path, 0, "", std::string("cannot open: ") + std::strerror(errno));
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) throw FileFormatError(path, 0, "", "read error");
    const std::string text = buffer.str();
    // A calibration file is a few kilobytes; anything this large is not one.
    constexpr size_t kMaxBytes = 16 << 20;
    if (text.size() > kMaxBytes)
        throw FileFormatError(path, 0, "", "file is larger than 16 MiB: not a calibration file");
    if (text.size() >= 2 && uint8_t(text[0]) == 0x1f && uint8_t(text[1]) == 0x8b)
        throw FileFormatError(path, 0, "",
                              "file is gzip-compressed; decompress it (gunzip) before use");
    int line = 1;
    for (char c : text) {
        if (c == '\n') ++line;
        if (c == '\0')
            throw FileFormatError(path, line, "", "file contains a NUL byte: not a text file");
    }
    return parseFileStorage(text, path);
}

FsMatrix toMatrix(const FsDocument& doc, const FsNode& node, std::string_view key) {
    FsMatrix m;
    m.line = node.line;
    auto number = [&](const FsNode& n, const char* what) {
        if (!n.isNumber())
            doc.fail(n, key, std::string(what) + " must be a number, found " + nodeKindName(n) +
                                 (n.text.empty() ? "" : " '" + n.text + "'"));
        return n.real;
    };
    const bool matrixLike = node.isMap() && node.find("rows") && node.find("cols") &&
                            node.find("data");
    if (!node.typeId.empty() && node.typeId != "opencv-matrix")
        doc.fail(node, key, "expected an opencv-matrix, found type '" + node.typeId + "'");
    if (node.typeId == "opencv-matrix" || matrixLike) {
        if (!node.isMap()) doc.fail(node, key, "opencv-matrix must be a map");
        auto field = [&](const char* name) -> const FsNode& {
            const FsNode* f = node.find(name);
            if (!f) doc.fail(node, key, std::string("opencv-matrix has no '") + name + "'");
            return *f;
        };
        const FsNode& rows = field("rows");
        const FsNode& cols = field("cols");
        const FsNode& dt = field("dt");
        const FsNode& data = field("data");
        if (rows.kind != FsNode::Kind::kInt || rows.integer < 1 || rows.integer > 100000)
            doc.fail(rows, key, "'rows' must be an integer in 1..100000, found '" + rows.text + "'");
        if (cols.kind != FsNode::Kind::kInt || cols.integer < 1 || cols.integer > 100000)
            doc.fail(cols, key, "'cols' must be an integer in 1..100000, found '" + cols.text + "'");
        m.rows = int(rows.integer);
        m.cols = int(cols.integer);
        if (int64_t(m.rows) * m.cols > 1000000)
            doc.fail(node, key, "matrix larger than 10^6 elements");
        std::string_view depth = dt.text;
        if (depth.size() == 2 && depth[0] == '1') depth.remove_prefix(1);  // "1d": one channel
        if (dt.kind != FsNode::Kind::kString || depth.size() != 1 ||
            std::string_view("ucwsifd").find(depth[0]) == std::string_view::npos)
            doc.fail(dt, key,
                     "'dt' must be one of u c w s i f d (single channel), found '" + dt.text + "'");
        m.depth = depth[0];
        const size_t expected = size_t(m.rows) * size_t(m.cols);
        if (data.kind == FsNode::Kind::kSeq) {
            for (const FsNode& v : data.items) m.data.push_back(number(v, "every 'data' element"));
        } else if (data.isNumber()) {
            m.data.push_back(data.real);
        } else if (data.kind != FsNode::Kind::kNone) {
            doc.fail(data, key, std::string("'data' must be a sequence of numbers, found ") +
                                    nodeKindName(data));
        }
        if (m.data.size() != expected)
            doc.fail(data, key,
                     "'data' has " + std::to_string(m.data.size()) + " values, but rows*cols = " +
                         std::to_string(m.rows) + "*" + std::to_string(m.cols) + " = " +
                         std::to_string(expected));
        // A 'f' matrix holds floats: take each value as the float it denotes, as OpenCV
        // does, so that both readers produce the same numbers.
        if (m.depth == 'f')
            for (double& v : m.data) v = double(float(v));
        if (m.depth != 'f' && m.depth != 'd') {
            for (size_t i = 0; i < m.data.size(); ++i)
                if (m.data[i] != std::floor(m.data[i]))
                    doc.fail(data.kind == FsNode::Kind::kSeq ? data.items[i] : data, key,
                             "dt '" + std::string(1, m.depth) + "' is an integer type, but data holds " +
                                 formatReal(m.data[i]));
        }
        return m;
    }
    if (node.isNumber()) {
        m.rows = m.cols = 1;
        m.data.push_back(node.real);
        return m;
    }
    if (node.kind == FsNode::Kind::kSeq && !node.items.empty()) {
        if (node.items[0].kind == FsNode::Kind::kSeq) {
            m.rows = int(node.items.size());
            m.cols = int(node.items[0].items.size());
            for (const FsNode& row : node.items) {
                if (row.kind != FsNode::Kind::kSeq || int(row.items.size()) != m.cols)
                    doc.fail(row, key, "every row must be a sequence of " + std::to_string(m.cols) +
                                           " numbers");
                for (const FsNode& v : row.items) m.data.push_back(number(v, "every element"));
            }
        } else {
            m.rows = int(node.items.size());
            m.cols = 1;
            for (const FsNode& v : node.items) m.data.push_back(number(v, "every element"));
        }
        return m;
    }
    doc.fail(node, key, std::string("expected a matrix, found ") + nodeKindName(node));
}

std::string formatReal(double v) {
    if (std::isnan(v)) return ".Nan";
    if (std::isinf(v)) return v > 0 ? ".Inf" : "-.Inf";
    char buf[64];
    if (v == std::floor(v) && std::fabs(v) < 1e15) {
        std::snprintf(buf, sizeof buf, "%.0f.", v);
        if (std::signbit(v) && v == 0) return "-0.";
    } else {
        std::snprintf(buf, sizeof buf, "%.16e", v);
    }
    return buf;
}

FileStorageWriter::FileStorageWriter(StorageFormat format) : format_(format) {
    out_ = format_ == StorageFormat::kXml ? "<?xml version=\"1.0\"?>\n<opencv_storage>\n"
                                          : "%YAML:1.0\n---\n";
}

void FileStorageWriter::checkKey(std::string_view key) {
    if (!validKey(key))
        throw std::invalid_argument("FileStorageWriter: '" + std::string(key) +
                                    "' is not a valid key (letters, digits, _ and -)");
}

void FileStorageWriter::openKey(std::string_view key) {
    checkKey(key);
    if (format_ == StorageFormat::kXml)
        out_.append("<").append(key).append(">");
    else
        out_.append(key).append(": ");
}

void FileStorageWriter::comment(std::string_view text) {
    std::istringstream lines{std::string(text)};
    for (std::string l; std::getline(lines, l);) {
        if (format_ == StorageFormat::kXml) {
            // "--" may not appear inside an XML comment.
            for (size_t p; (p = l.find("--")) != std::string::npos;) l.replace(p, 2, "- -");
            out_ += "<!-- " + l + " -->\n";
        } else {
            out_ += "# " + l + "\n";
        }
    }
}

void FileStorageWriter::integer(std::string_view key, int64_t value) {
    openKey(key);
    out_ += std::to_string(value);
    out_ += format_ == StorageFormat::kXml ? "</" + std::string(key) + ">\n" : "\n";
}

void FileStorageWriter::real(std::string_view key, double value) {
    openKey(key);
    out_ += formatReal(value);
    out_ += format_ == StorageFormat::kXml ? "</" + std::string(key) + ">\n" : "\n";
}

void FileStorageWriter::string(std::string_view key, std::string_view value) {
    if (value.find('\n') != std::string_view::npos)
        throw std::invalid_argument("FileStorageWriter: strings may not contain newlines");
    openKey(key);
    if (format_ == StorageFormat::kXml)
        out_ += "\"" + xmlEscape(value) + "\"</" + std::string(key) + ">\n";
    else
        out_ += yamlQuote(value) + "\n";
}

void FileStorageWriter::matrix(std::string_view key, int rows, int cols,
                               std::span<const double> data) {
    if (rows < 1 || cols < 1 || data.size() != size_t(rows) * size_t(cols))
        throw std::invalid_argument("FileStorageWriter: matrix data does not match its shape");
    const bool xml = format_ == StorageFormat::kXml;
    if (xml) {
        checkKey(key);
        out_ += "<" + std::string(key) + " type_id=\"opencv-matrix\">\n  <rows>" +
                std::to_string(rows) + "</rows>\n  <cols>" + std::to_string(cols) +
                "</cols>\n  <dt>d</dt>\n  <data>\n    ";
    } else {
        openKey(key);
        out_ += "!!opencv-matrix\n   rows: " + std::to_string(rows) + "\n   cols: " +
                std::to_string(cols) + "\n   dt: d\n   data: [ ";
    }
    size_t lineLength = 0;
    for (size_t i = 0; i < data.size(); ++i) {
        std::string v = formatReal(data[i]);
        if (!xml && i + 1 < data.size()) v += ",";
        if (lineLength > 0 && lineLength + v.size() > 66) {
            out_ += xml ? "\n    " : "\n       ";
            lineLength = 0;
        } else if (i > 0) {
            out_ += ' ';
        }
        out_ += v;
        lineLength += v.size() + 1;
    }
    out_ += xml ? "</data></" + std::string(key) + ">\n" : " ]\n";
}

std::string FileStorageWriter::finish() {
    if (format_ == StorageFormat::kXml) out_ += "</opencv_storage>\n";
    return std::move(out_);
}

void writeFileAtomically(const std::string& path, std::string_view content) {
    const std::string tmp = path + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f)
        throw FileFormatError(path, 0, "", std::string("cannot create: ") + std::strerror(errno));
    const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
    const int savedErrno = errno;
    if (std::fclose(f) != 0 || !written) {
        std::remove(tmp.c_str());
        throw FileFormatError(path, 0, "",
                              std::string("write failed: ") + std::strerror(written ? errno : savedErrno));
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const int e = errno;
        std::remove(tmp.c_str());
        throw FileFormatError(path, 0, "", std::string("cannot replace: ") + std::strerror(e));
    }
}

StorageFormat storageFormatFromName(const std::string& path) {
    auto endsWith = [&](std::string_view s) {
        return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
    };
    if (endsWith(".xml")) return StorageFormat::kXml;
    if (endsWith(".yml") || endsWith(".yaml")) return StorageFormat::kYaml;
    throw FileFormatError(path, 0, "", "unknown file type: the name must end in .yml, .yaml or .xml");
}

}  // namespace st
