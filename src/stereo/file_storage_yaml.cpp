// The YAML that OpenCV's FileStorage reads and writes: block maps and sequences by
// indentation, flow [..] and {..} collections (which may span lines), plain and quoted
// scalars, "!!tag" types, "# comments", the "%YAML:1.0" directive and "---" / "...".
// Anchors, aliases, block scalars (| >) and multi-line plain scalars are refused with a
// message rather than guessed at.

#include <string>

#include "stereo/file_storage_parsers.h"

namespace st::detail {
namespace {

class YamlParser {
public:
    YamlParser(std::string_view text, const std::string& file) : s_(text), file_(file) {}

    FsNode parseDocument() {
        skipPreamble();
        const int indent = nextContentIndent();
        if (indent < 0) fail(line_, "file holds no keys");
        FsNode root;
        if (peek() == '{') {
            root = parseFlowMap();
            expectLineEnd();
            if (nextContentIndent() >= 0) fail(line_, "text after the top-level map");
        } else if (peek() == '-' && isBlank(peek(1))) {
            fail(line_, "the top level is a sequence; a calibration file is a map of keys");
        } else {
            root = parseBlockMap(indent);
            if (nextContentIndent() >= 0)
                fail(line_, "unexpected indentation (a key must start at column " +
                                std::to_string(indent + 1) + ")");
        }
        return root;
    }

private:
    [[noreturn]] void fail(int line, std::string reason) const {
        throw FileFormatError(file_, line, key_, std::move(reason));
    }

    char peek(size_t ahead = 0) const { return pos_ + ahead < s_.size() ? s_[pos_ + ahead] : '\0'; }
    bool atEnd() const { return pos_ >= s_.size() || endOfDocument_; }
    static bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\0'; }
    int column() const { return int(pos_ - lineStart_); }

    void advance() {
        if (s_[pos_] == '\n') {
            ++line_;
            lineStart_ = pos_ + 1;
        }
        ++pos_;
    }
    void skipInlineSpace() {
        while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\r'))
            ++pos_;
    }
    void skipRestOfLine() {
        while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
    }
    bool atLineEnd() const {
        const char c = peek();
        return c == '\n' || c == '\0' || c == '#';
    }
    // After a complete value only spaces and a comment may follow on its line.
    void expectLineEnd() {
        skipInlineSpace();
        if (!atLineEnd())
            fail(line_, "unexpected text '" + std::string(s_.substr(pos_, lineRest())) +
                            "' after the value");
        skipRestOfLine();
    }
    size_t lineRest() const {
        size_t e = s_.find('\n', pos_);
        return (e == std::string_view::npos ? s_.size() : e) - pos_;
    }

    // "%YAML:1.0" (OpenCV's spelling) or "%YAML 1.0", then an optional "---".
    void skipPreamble() {
        if (s_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = lineStart_ = 3;
        for (;;) {
            if (nextContentIndent() != 0) break;
            if (peek() == '%') {
                skipRestOfLine();
            } else if (s_.substr(pos_, 3) == "---" && isBlank(peek(3))) {
                pos_ += 3;
                skipInlineSpace();
                if (!atLineEnd()) fail(line_, "content on the '---' line is not supported");
            } else {
                break;
            }
        }
        preambleDone_ = true;
    }

    // Moves to the next character holding content (skipping blank lines and comments)
    // and returns its column, or -1 at the end of the document ("..." ends it too).
    int nextContentIndent() {
        for (;;) {
            if (pos_ >= s_.size() || endOfDocument_) return -1;
            skipInlineSpace();
            if (pos_ >= s_.size()) return -1;
            const char c = s_[pos_];
            if (c == '\n') {
                advance();
                continue;
            }
            if (c == '#') {
                skipRestOfLine();
                continue;
            }
            if (onlySpaceBefore()) {
                for (size_t p = lineStart_; p < pos_; ++p)
                    if (s_[p] == '\t')
                        fail(line_, "tab character in indentation (YAML indents with spaces)");
                if (column() == 0 && preambleDone_ && isBlank(peek(3))) {
                    if (s_.substr(pos_, 3) == "...") {
                        endOfDocument_ = true;
                        return -1;
                    }
                    if (s_.substr(pos_, 3) == "---")
                        fail(line_, "a second document ('---') is not supported");
                }
            }
            return column();
        }
    }
    bool onlySpaceBefore() const {
        for (size_t p = lineStart_; p < pos_; ++p)
            if (s_[p] != ' ' && s_[p] != '\t' && s_[p] != '\r') return false;
        return true;
    }

    FsNode parseBlockMap(int indent) {
        FsNode map;
        map.kind = FsNode::Kind::kMap;
        map.line = line_;
        const std::string outerKey = key_;
        for (;;) {
            const int ind = nextContentIndent();
            if (ind < 0 || ind < indent) break;
            if (ind > indent)
                fail(line_, "unexpected indentation (expected a key at column " +
                                std::to_string(indent + 1) + ")");
            if (peek() == '-' && isBlank(peek(1)))
                fail(line_, "a sequence item '-' where a key was expected");
            const int keyLine = line_;
            std::string key = parseKey();
            key_ = key;
            FsNode value = parseValueAfterIndicator(indent, /*inMap=*/true);
            if (value.line == 0) value.line = keyLine;
            addMapEntry(map, std::move(key), std::move(value), file_);
            key_ = outerKey;
        }
        return map;
    }

    std::string parseKey() {
        const int keyLine = line_;
        std::string key;
        if (peek() == '"' || peek() == '\'') {
            key = parseQuoted();
        } else {
            while (pos_ < s_.size() && s_[pos_] != '\n' &&
                   !(s_[pos_] == ':' && isBlank(peek(1))) &&
                   !(s_[pos_] == '#' && pos_ > 0 && isBlank(s_[pos_ - 1])))
                key += s_[pos_++];
            while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
        }
        skipInlineSpace();
        if (peek() != ':' || !isBlank(peek(1)))
            fail(keyLine, "expected 'key: value', found '" + key + "'");
        ++pos_;
        if (key.empty()) fail(keyLine, "empty key");
        return key;
    }

    // The value after "key:" or "- ": inline on this line, or a block below it.
    FsNode parseValueAfterIndicator(int indent, bool inMap) {
        const int indicatorLine = line_;
        skipInlineSpace();
        std::string tag;
        if (peek() == '!') {
            while (!isBlank(peek())) tag += s_[pos_++];
            skipInlineSpace();
        }
        FsNode value;
        if (atLineEnd()) {
            skipRestOfLine();
            value = parseBlockBelow(indent, inMap);
            value.line = indicatorLine;  // report a block by the key that introduces it
        } else {
            value = parseInline();
        }
        if (!tag.empty()) applyTag(value, tag);
        return value;
    }

    void applyTag(FsNode& value, const std::string& tag) {
        std::string t = tag;
        if (t.rfind("!!", 0) == 0)
            t = t.substr(2);
        else if (t.rfind("!", 0) == 0)
            t = t.substr(1);
        if (t.rfind("<tag:yaml.org,2002:", 0) == 0 && t.back() == '>')
            t = t.substr(19, t.size() - 20);
        if (t == "str" || t == "map" || t == "seq" || t == "int" || t == "float") return;
        value.typeId = t;
    }

    FsNode parseBlockBelow(int indent, bool inMap) {
        const int ind = nextContentIndent();
        FsNode none;
        if (ind < 0) return none;
        const bool seqItem = peek() == '-' && isBlank(peek(1));
        // A sequence may sit at its key's own indentation ("key:\n- a\n- b").
        if (ind > indent || (inMap && seqItem && ind == indent)) {
            if (seqItem) return parseBlockSeq(ind);
            return parseBlockMap(ind);
        }
        return none;
    }

    FsNode parseBlockSeq(int indent) {
        FsNode seq;
        seq.kind = FsNode::Kind::kSeq;
        seq.line = line_;
        for (;;) {
            const int ind = nextContentIndent();
            if (ind < 0 || ind < indent) break;
            if (ind > indent)
                fail(line_, "unexpected indentation inside a sequence (items start at column " +
                                std::to_string(indent + 1) + ")");
            if (!(peek() == '-' && isBlank(peek(1)))) break;
            ++pos_;
            skipInlineSpace();
            const int itemColumn = column();
            if (!atLineEnd() && lineHoldsKey()) {
                seq.items.push_back(parseBlockMap(itemColumn));
            } else {
                FsNode item = parseValueAfterIndicator(indent, /*inMap=*/false);
                if (item.line == 0) item.line = line_;
                seq.items.push_back(std::move(item));
            }
        }
        return seq;
    }

    // Whether the rest of the line reads "key: ..." (a map written inline after "- ").
    bool lineHoldsKey() const {
        const char c = peek();
        if (c == '[' || c == '{' || c == '"' || c == '\'' || c == '!') return false;
        for (size_t p = pos_; p < s_.size() && s_[p] != '\n'; ++p) {
            if (s_[p] == '#' && isBlank(s_[p - 1])) return false;
            if (s_[p] == ':' && (p + 1 >= s_.size() || isBlank(s_[p + 1]))) return true;
        }
        return false;
    }

    FsNode parseInline() {
        const char c = peek();
        FsNode v;
        if (c == '[') {
            v = parseFlowSeq();
        } else if (c == '{') {
            v = parseFlowMap();
        } else if (c == '"' || c == '\'') {
            const int l = line_;
            v = scalarNode(parseQuoted(), l, true);
        } else if (c == '|' || c == '>') {
            fail(line_, "block scalars ('|' and '>') are not supported");
        } else if (c == '&' || c == '*') {
            fail(line_, "anchors and aliases ('&', '*') are not supported");
        } else {
            const int l = line_;
            std::string text;
            while (pos_ < s_.size() && s_[pos_] != '\n' &&
                   !(s_[pos_] == '#' && isBlank(s_[pos_ - 1])))
                text += s_[pos_++];
            while (!text.empty() && isBlank(text.back())) text.pop_back();
            if (text.find(": ") != std::string::npos || text.back() == ':')
                fail(l, "a 'key: value' pair cannot follow a key on the same line");
            v = scalarNode(std::move(text), l, false);
        }
        expectLineEnd();
        return v;
    }

    void skipFlowSpace(int openLine, char closer) {
        for (;;) {
            if (pos_ >= s_.size())
                fail(line_, std::string("file ends inside a '") + (closer == ']' ? '[' : '{') +
                                "' opened at line " + std::to_string(openLine));
            const char c = s_[pos_];
            if (c == '#' && (pos_ == 0 || isBlank(s_[pos_ - 1]))) {
                skipRestOfLine();
            } else if (isBlank(c)) {
                advance();
            } else {
                return;
            }
        }
    }

    FsNode parseFlowItem(int openLine, char closer, bool asKey) {
        skipFlowSpace(openLine, closer);
        const char c = peek();
        if (c == '[') return parseFlowSeq();
        if (c == '{') return parseFlowMap();
        const int l = line_;
        if (c == '"' || c == '\'') return scalarNode(parseQuoted(), l, true);
        std::string text;
        while (pos_ < s_.size()) {
            const char d = s_[pos_];
            if (d == ',' || d == ']' || d == '}' || d == '\n' || d == '[' || d == '{') break;
            if (d == '#' && isBlank(s_[pos_ - 1])) break;
            if (asKey && d == ':' && isBlank(peek(1))) break;
            text += d;
            ++pos_;
        }
        while (!text.empty() && isBlank(text.back())) text.pop_back();
        if (text.empty()) fail(l, std::string("empty element in a '") + (closer == ']' ? '[' : '{') +
                                      "' collection");
        return scalarNode(std::move(text), l, false);
    }

    FsNode parseFlowSeq() {
        FsNode seq;
        seq.kind = FsNode::Kind::kSeq;
        seq.line = line_;
        const int open = line_;
        ++pos_;  // '['
        skipFlowSpace(open, ']');
        if (peek() == ']') {
            ++pos_;
            return seq;
        }
        for (;;) {
            seq.items.push_back(parseFlowItem(open, ']', false));
            skipFlowSpace(open, ']');
            const char c = peek();
            ++pos_;
            if (c == ']') return seq;
            if (c != ',')
                fail(line_, std::string("expected ',' or ']' in the sequence opened at line ") +
                                std::to_string(open) + ", found '" + c + "'");
        }
    }

    FsNode parseFlowMap() {
        FsNode map;
        map.kind = FsNode::Kind::kMap;
        map.line = line_;
        const int open = line_;
        ++pos_;  // '{'
        skipFlowSpace(open, '}');
        if (peek() == '}') {
            ++pos_;
            return map;
        }
        const std::string outerKey = key_;
        for (;;) {
            FsNode keyNode = parseFlowItem(open, '}', true);
            if (keyNode.kind == FsNode::Kind::kSeq || keyNode.kind == FsNode::Kind::kMap)
                fail(keyNode.line, "a map key must be a scalar");
            skipFlowSpace(open, '}');
            if (peek() != ':')
                fail(line_, "expected ':' after key '" + keyNode.text + "' in the map opened at line " +
                                std::to_string(open));
            ++pos_;
            key_ = keyNode.text;
            FsNode value = parseFlowItem(open, '}', false);
            addMapEntry(map, keyNode.text, std::move(value), file_);
            key_ = outerKey;
            skipFlowSpace(open, '}');
            const char c = peek();
            ++pos_;
            if (c == '}') return map;
            if (c != ',')
                fail(line_, std::string("expected ',' or '}' in the map opened at line ") +
                                std::to_string(open) + ", found '" + c + "'");
        }
    }

    std::string parseQuoted() {
        const char quote = s_[pos_++];
        const int l = line_;
        std::string out;
        for (;;) {
            if (pos_ >= s_.size() || s_[pos_] == '\n')
                fail(l, "string not closed on its line (missing " + std::string(1, quote) + ")");
            const char c = s_[pos_++];
            if (c == quote) {
                if (quote == '\'' && peek() == '\'') {
                    out += '\'';
                    ++pos_;
                    continue;
                }
                return out;
            }
            if (c == '\\' && quote == '"') {
                if (pos_ >= s_.size()) fail(l, "string ends in a backslash");
                const char e = s_[pos_++];
                switch (e) {
                    case 'n': out += '\n'; break;
                    case 't': out += '\t'; break;
                    case '\\': out += '\\'; break;
                    case '"': out += '"'; break;
                    case '/': out += '/'; break;
                    default: fail(l, std::string("unsupported escape '\\") + e + "' in a string");
                }
                continue;
            }
            out += c;
        }
    }

    std::string_view s_;
    const std::string& file_;
    size_t pos_ = 0;
    size_t lineStart_ = 0;
    int line_ = 1;
    bool endOfDocument_ = false;
    bool preambleDone_ = false;
    std::string key_;  // innermost key being parsed, for messages
};

}  // namespace

FsNode parseYaml(std::string_view text, const std::string& file) {
    return YamlParser(text, file).parseDocument();
}

}  // namespace st::detail
