// The XML flavour of OpenCV's FileStorage: <opencv_storage> holding one element per key;
// an element holds either child elements (a map, or a sequence when they are all "<_>")
// or whitespace-separated values (one value: a scalar; several: a sequence), with
// "quoted strings" for text containing spaces; type_id="opencv-matrix" marks matrices.

#include <string>

#include "stereo/file_storage_parsers.h"

namespace st::detail {
namespace {

class XmlParser {
public:
    XmlParser(std::string_view text, const std::string& file) : s_(text), file_(file) {}

    FsNode parseDocument() {
        if (s_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
        skipMisc();
        if (s_.substr(pos_, 5) == "<?xml") {
            const size_t end = s_.find("?>", pos_);
            if (end == std::string_view::npos) fail(line_, "unterminated '<?xml' declaration");
            moveTo(end + 2);
        }
        skipMisc();
        if (pos_ >= s_.size() || peek() != '<') fail(line_, "expected the <opencv_storage> element");
        const int rootLine = line_;
        Tag root = parseOpenTag();
        if (root.name != "opencv_storage")
            fail(rootLine, "the root element is <" + root.name + ">, expected <opencv_storage>");
        FsNode node;
        if (root.selfClosing) {
            node.kind = FsNode::Kind::kMap;
            node.line = rootLine;
        } else {
            node = parseContent(root, rootLine);
        }
        if (node.kind == FsNode::Kind::kNone) {
            node.kind = FsNode::Kind::kMap;
            node.line = rootLine;
        }
        if (node.kind != FsNode::Kind::kMap)
            fail(rootLine, "<opencv_storage> must hold named elements");
        skipMisc();
        if (pos_ < s_.size()) fail(line_, "text after </opencv_storage>");
        return node;
    }

private:
    struct Tag {
        std::string name;
        std::string typeId;
        bool selfClosing = false;
    };

    [[noreturn]] void fail(int line, std::string reason) const {
        throw FileFormatError(file_, line, key_, std::move(reason));
    }
    char peek(size_t ahead = 0) const { return pos_ + ahead < s_.size() ? s_[pos_ + ahead] : '\0'; }
    static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
    void advance() {
        if (s_[pos_] == '\n') ++line_;
        ++pos_;
    }
    void moveTo(size_t p) {
        while (pos_ < p && pos_ < s_.size()) advance();
    }
    void skipSpace() {
        while (pos_ < s_.size() && isSpace(s_[pos_])) advance();
    }
    // Spaces and comments between elements.
    void skipMisc() {
        for (;;) {
            skipSpace();
            if (s_.substr(pos_, 4) != "<!--") return;
            skipComment();
        }
    }
    void skipComment() {
        const int open = line_;
        const size_t end = s_.find("-->", pos_ + 4);
        if (end == std::string_view::npos)
            fail(open, "comment opened here is never closed ('-->')");
        moveTo(end + 3);
    }

    static bool nameChar(char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '_' || c == '-' || c == '.' || c == ':';
    }
    std::string parseName() {
        std::string name;
        while (pos_ < s_.size() && nameChar(s_[pos_])) name += s_[pos_++];
        if (name.empty()) fail(line_, "expected an element name after '<'");
        return name;
    }

    Tag parseOpenTag() {
        const int open = line_;
        ++pos_;  // '<'
        Tag tag;
        tag.name = parseName();
        for (;;) {
            skipSpace();
            if (pos_ >= s_.size()) fail(open, "file ends inside the tag <" + tag.name + ">");
            if (peek() == '>') {
                ++pos_;
                return tag;
            }
            if (peek() == '/' && peek(1) == '>') {
                pos_ += 2;
                tag.selfClosing = true;
                return tag;
            }
            const std::string attr = parseName();
            skipSpace();
            if (peek() != '=') fail(line_, "attribute '" + attr + "' of <" + tag.name + "> has no value");
            ++pos_;
            skipSpace();
            const char q = peek();
            if (q != '"' && q != '\'')
                fail(line_, "attribute '" + attr + "' of <" + tag.name + "> must be quoted");
            ++pos_;
            std::string value;
            while (pos_ < s_.size() && s_[pos_] != q) {
                if (s_[pos_] == '\n') ++line_;
                value += s_[pos_++];
            }
            if (pos_ >= s_.size()) fail(open, "unterminated attribute value in <" + tag.name + ">");
            ++pos_;
            if (attr == "type_id") tag.typeId = decodeEntities(value, line_);
        }
    }

    std::string decodeEntities(std::string_view raw, int line) const {
        std::string out;
        for (size_t i = 0; i < raw.size(); ++i) {
            if (raw[i] != '&') {
                out += raw[i];
                continue;
            }
            const size_t semi = raw.find(';', i);
            if (semi == std::string_view::npos) fail(line, "'&' without a closing ';'");
            const std::string_view ent = raw.substr(i + 1, semi - i - 1);
            if (ent == "lt") out += '<';
            else if (ent == "gt") out += '>';
            else if (ent == "amp") out += '&';
            else if (ent == "quot") out += '"';
            else if (ent == "apos") out += '\'';
            else if (ent.size() > 1 && ent[0] == '#') {
                const bool hex = ent[1] == 'x';
                const std::string digits(ent.substr(hex ? 2 : 1));
                const long code = std::strtol(digits.c_str(), nullptr, hex ? 16 : 10);
                if (code <= 0 || code > 127) fail(line, "only ASCII character references are supported");
                out += char(code);
            } else {
                fail(line, "unknown entity '&" + std::string(ent) + ";'");
            }
            i = semi;
        }
        return out;
    }

    // Everything up to the element's closing tag.
    FsNode parseContent(const Tag& tag, int openLine) {
        std::vector<FsNode> values;
        std::vector<std::string> names;
        bool sawChild = false, sawText = false;
        for (;;) {
            skipSpace();
            if (pos_ >= s_.size())
                fail(line_, "file ends inside <" + tag.name + "> opened at line " +
                                std::to_string(openLine));
            if (s_.substr(pos_, 4) == "<!--") {
                skipComment();
                continue;
            }
            if (peek() == '<' && peek(1) == '/') {
                const int closeLine = line_;
                pos_ += 2;
                const std::string name = parseName();
                skipSpace();
                if (peek() != '>') fail(closeLine, "malformed closing tag </" + name);
                ++pos_;
                if (name != tag.name)
                    fail(closeLine, "</" + name + "> closes <" + tag.name + "> opened at line " +
                                        std::to_string(openLine));
                break;
            }
            if (peek() == '<') {
                if (peek(1) == '!' || peek(1) == '?')
                    fail(line_, "unsupported markup inside <" + tag.name + ">");
                const int childLine = line_;
                Tag child = parseOpenTag();
                const std::string outerKey = key_;
                if (tag.name == "opencv_storage") key_ = child.name;
                FsNode node;
                if (!child.selfClosing) node = parseContent(child, childLine);
                node.line = childLine;
                if (!child.typeId.empty()) node.typeId = child.typeId;
                key_ = outerKey;
                values.push_back(std::move(node));
                names.push_back(child.name);
                sawChild = true;
                continue;
            }
            values.push_back(parseTextValue());
            names.emplace_back();
            sawText = true;
        }
        FsNode node;
        node.line = openLine;
        node.typeId = tag.typeId;
        bool allAnonymous = true;
        for (size_t i = 0; i < names.size(); ++i)
            if (!names[i].empty() && names[i] != "_") allAnonymous = false;
        if (values.empty()) return node;  // an empty element
        if (sawChild && !allAnonymous) {
            if (sawText)
                fail(openLine, "<" + tag.name + "> mixes text with named elements");
            node.kind = FsNode::Kind::kMap;
            for (size_t i = 0; i < values.size(); ++i) {
                if (names[i] == "_")
                    fail(values[i].line, "<" + tag.name + "> mixes <_> items with named elements");
                addMapEntry(node, names[i], std::move(values[i]), file_);
            }
            return node;
        }
        if (!sawChild && values.size() == 1) {
            FsNode scalar = std::move(values[0]);
            scalar.line = openLine;
            scalar.typeId = tag.typeId;
            return scalar;
        }
        node.kind = FsNode::Kind::kSeq;
        node.items = std::move(values);
        return node;
    }

    FsNode parseTextValue() {
        const int l = line_;
        std::string raw;
        if (peek() == '"') {
            ++pos_;
            while (pos_ < s_.size() && s_[pos_] != '"' && s_[pos_] != '<') {
                if (s_[pos_] == '\n') ++line_;
                raw += s_[pos_++];
            }
            if (peek() != '"') fail(l, "string not closed (missing '\"')");
            ++pos_;
            return scalarNode(decodeEntities(raw, l), l, true);
        }
        while (pos_ < s_.size() && !isSpace(s_[pos_]) && s_[pos_] != '<') raw += s_[pos_++];
        return scalarNode(decodeEntities(raw, l), l, false);
    }

    std::string_view s_;
    const std::string& file_;
    size_t pos_ = 0;
    int line_ = 1;
    std::string key_;
};

}  // namespace

FsNode parseXml(std::string_view text, const std::string& file) {
    return XmlParser(text, file).parseDocument();
}

}  // namespace st::detail
