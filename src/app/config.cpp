#include "app/config.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

namespace st {
namespace {

const char* typeName(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::table: return "a table";
        case toml::node_type::array: return "an array";
        case toml::node_type::string: return "a string";
        case toml::node_type::integer: return "an integer";
        case toml::node_type::floating_point: return "a number";
        case toml::node_type::boolean: return "a boolean";
        case toml::node_type::date: return "a date";
        case toml::node_type::time: return "a time";
        case toml::node_type::date_time: return "a date-time";
        default: return "nothing";
    }
}

std::string describe(const toml::node& n) {
    std::ostringstream s;
    s << typeName(n);
    if (n.is_string()) s << " \"" << n.as_string()->get() << '"';
    else if (n.is_integer()) s << ' ' << n.as_integer()->get();
    else if (n.is_floating_point()) s << ' ' << n.as_floating_point()->get();
    else if (n.is_boolean()) s << ' ' << (n.as_boolean()->get() ? "true" : "false");
    return s.str();
}

// Reads one TOML table, remembering which keys were used so that leftovers (typos)
// are reported, and turning every problem into a ConfigError with a file position.
class Section {
public:
    Section(const std::string& file, const toml::table& table, std::string path)
        : file_(file), table_(table), path_(std::move(path)) {}

    [[noreturn]] void fail(const toml::source_region& where, const std::string& key,
                           const std::string& what) const {
        std::ostringstream s;
        s << file_;
        if (where.begin.line) s << ':' << where.begin.line << ':' << where.begin.column;
        s << ": " << key << ": " << what;
        throw ConfigError(s.str());
    }
    [[noreturn]] void failHere(const std::string& what) const {
        fail(table_.source(), path_.empty() ? "(top level)" : path_, what);
    }
    std::string keyPath(std::string_view key) const {
        return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
    }

    const toml::node* find(std::string_view key) {
        used_.insert(std::string(key));
        return table_.get(key);
    }
    const toml::node& require(std::string_view key, const char* expected) {
        const toml::node* n = find(key);
        if (!n) failHere("missing key '" + std::string(key) + "': expected " + expected);
        return *n;
    }

    int64_t integer(std::string_view key, int64_t fallback, int64_t lo, int64_t hi,
                    bool required = false) {
        std::ostringstream want;
        want << "an integer from " << lo << " to " << hi;
        const toml::node* n = required ? &require(key, want.str().c_str()) : find(key);
        if (!n) return fallback;
        if (!n->is_integer()) fail(n->source(), keyPath(key), "expected " + want.str() + ", got " + describe(*n));
        const int64_t v = n->as_integer()->get();
        if (v < lo || v > hi) fail(n->source(), keyPath(key), "expected " + want.str() + ", got " + describe(*n));
        return v;
    }
    double number(std::string_view key, double fallback, double lo, double hi) {
        const toml::node* n = find(key);
        if (!n) return fallback;
        std::ostringstream want;
        want << "a number from " << lo << " to " << hi;
        if (!n->is_number()) fail(n->source(), keyPath(key), "expected " + want.str() + ", got " + describe(*n));
        const double v = n->value<double>().value();
        if (!(v >= lo && v <= hi)) fail(n->source(), keyPath(key), "expected " + want.str() + ", got " + describe(*n));
        return v;
    }
    bool boolean(std::string_view key, bool fallback) {
        const toml::node* n = find(key);
        if (!n) return fallback;
        if (!n->is_boolean()) fail(n->source(), keyPath(key), "expected true or false, got " + describe(*n));
        return n->as_boolean()->get();
    }
    std::string string(std::string_view key, const std::string& fallback, bool required = false) {
        const toml::node* n = required ? &require(key, "a string") : find(key);
        if (!n) return fallback;
        if (!n->is_string()) fail(n->source(), keyPath(key), "expected a string, got " + describe(*n));
        const std::string& v = n->as_string()->get();
        if (v.empty()) fail(n->source(), keyPath(key), "expected a non-empty string");
        return v;
    }
    // One of `choices`; returns its index.
    size_t choice(std::string_view key, const std::vector<std::string_view>& choices,
                  size_t fallback, bool required = false) {
        std::string list;
        for (auto c : choices) list += (list.empty() ? "" : ", ") + std::string("\"") + std::string(c) + '"';
        const toml::node* n = required ? &require(key, ("one of " + list).c_str()) : find(key);
        if (!n) return fallback;
        if (n->is_string()) {
            const auto it = std::find(choices.begin(), choices.end(), n->as_string()->get());
            if (it != choices.end()) return size_t(it - choices.begin());
        }
        fail(n->source(), keyPath(key), "expected one of " + list + ", got " + describe(*n));
    }
    // A fixed-length array of numbers within [lo, hi].
    template <size_t N, typename V>
    bool numbers(std::string_view key, std::array<V, N>& out, double lo, double hi) {
        const toml::node* n = find(key);
        if (!n) return false;
        std::ostringstream want;
        want << "an array of " << N << (std::is_integral_v<V> ? " integers" : " numbers")
             << " from " << lo << " to " << hi;
        const toml::array* a = n->as_array();
        if (!a || a->size() != N) fail(n->source(), keyPath(key), "expected " + want.str() + ", got " + describe(*n) + (a ? " of " + std::to_string(a->size()) : ""));
        for (size_t i = 0; i < N; ++i) {
            const toml::node& e = *a->get(i);
            const bool ok = std::is_integral_v<V> ? e.is_integer() : e.is_number();
            const double v = ok ? e.value<double>().value() : 0;
            if (!ok || !(v >= lo && v <= hi))
                fail(e.source(), keyPath(key) + "[" + std::to_string(i) + "]", "expected " + want.str() + ", got " + describe(e));
            out[i] = V(v);
        }
        return true;
    }
    const toml::table* table(std::string_view key) {
        const toml::node* n = find(key);
        if (!n) return nullptr;
        if (!n->is_table()) fail(n->source(), keyPath(key), "expected a table, got " + describe(*n));
        return n->as_table();
    }
    // Every key must have been read: anything else is a typo or a misplaced setting.
    void finish(const std::vector<std::string_view>& known) const {
        for (auto&& [key, node] : table_) {
            if (used_.count(std::string(key.str()))) continue;
            std::string list;
            for (auto k : known) list += (list.empty() ? "" : ", ") + std::string(k);
            fail(key.source(), keyPath(key.str()), "unknown key; expected one of: " + list);
        }
    }
    const std::string& file() const { return file_; }
    const toml::table& raw() const { return table_; }

private:
    const std::string& file_;
    const toml::table& table_;
    std::string path_;
    std::set<std::string> used_;
};

std::string resolve(const std::string& file, const std::string& path) {
    namespace fs = std::filesystem;
    if (path.empty() || path == "-" || fs::path(path).is_absolute()) return path;
    return (fs::path(file).parent_path() / path).lexically_normal().string();
}

CameraConfig readCamera(Section& s) {
    CameraConfig c;
    c.name = s.string("name", "", true);
    c.kind = CameraKind(s.choice("source", {"v4l2", "libcamera", "aravis", "replay", "test-pattern"}, 0, true));
    const bool needsDevice = c.kind != CameraKind::kTestPattern;
    c.device = s.string("device", "", needsDevice);
    if (c.kind == CameraKind::kReplay) c.device = resolve(s.file(), c.device);
    c.width = int(s.integer("width", 640, 16, 8192));
    c.height = int(s.integer("height", 480, 16, 8192));
    if (const toml::node* n = s.find("format")) {
        const auto f = n->is_string() ? parsePixelFormat(n->as_string()->get()) : std::nullopt;
        if (!f)
            s.fail(n->source(), s.keyPath("format"),
                   "expected a pixel format (grey, rgb24, bgr24, yuyv, uyvy, nv12, bayer_rggb, "
                   "bayer_bggr, bayer_grbg, bayer_gbrg), got " + describe(*n));
        c.format = *f;
    }
    if (c.width % xAlignment(c.format) || c.height % yAlignment(c.format))
        s.failHere("width and height must be multiples of " + std::to_string(xAlignment(c.format)) +
                   " for format " + std::string(name(c.format)) + ", got " + std::to_string(c.width) +
                   "x" + std::to_string(c.height));
    c.fps = int(s.integer("fps", 30, 1, 1000));
    c.buffers = int(s.integer("buffers", 4, 2, 32));
    c.cpu = int(s.integer("cpu", -1, -1, 1023));
    c.frames = s.integer("frames", 0, 0, INT64_MAX);
    c.loop = s.boolean("loop", false);
    if (const toml::node* n = s.find("pattern"); n && c.kind != CameraKind::kReplay)
        s.fail(n->source(), s.keyPath("pattern"), "only replay cameras take a file name pattern");
    c.pattern = s.string("pattern", "");
    c.preload = s.boolean("preload", false);
    c.discs = int(s.integer("discs", 5, 1, 8));
    if (const toml::node* n = s.find("realtime"); n && c.kind != CameraKind::kReplay && c.kind != CameraKind::kTestPattern)
        s.fail(n->source(), s.keyPath("realtime"), "only replay and test-pattern cameras can run unpaced");
    c.paced = s.boolean("realtime", true);
    s.finish({"name", "source", "device", "width", "height", "format", "fps", "buffers", "cpu", "frames", "loop",
              "pattern", "preload", "discs", "realtime"});
    return c;
}

TargetConfig readTarget(Section& s) {
    TargetConfig t;
    t.name = s.string("name", "", true);
    if (t.name.size() > 31) s.fail(s.raw().get("name")->source(), s.keyPath("name"), "expected at most 31 characters");
    int taught = 0;
    ColourTeach& c = t.colour;
    if (s.numbers("rgb", c.rgb, 0, 255)) { c.kind = ColourTeach::Kind::kRgb; ++taught; }
    if (s.numbers("click", c.click, 0, 8191)) { c.kind = ColourTeach::Kind::kClick; ++taught; }
    if (const toml::table* hsi = s.table("hsi")) {
        Section h(s.file(), *hsi, s.keyPath("hsi"));
        if (!h.numbers("hue", c.hue, 0, 360)) h.failHere("missing key 'hue': expected [from, to] in degrees");
        h.numbers("saturation", c.saturation, 0, 1);
        h.numbers("intensity", c.intensity, 0, 1);
        h.finish({"hue", "saturation", "intensity"});
        c.kind = ColourTeach::Kind::kHsi;
        ++taught;
    }
    if (taught != 1)
        s.failHere(taught == 0 ? "no colour: expected one of rgb = [r, g, b], click = [x, y] or hsi = {...}"
                               : "more than one colour: expected exactly one of rgb, click or hsi");
    c.tolerance = int(s.integer("tolerance", 24, 1, 255));
    t.minArea = int(s.integer("min_area", 12, 1, 1 << 24));
    t.colourClass = s.string("colour_class", "");
    s.finish({"name", "rgb", "click", "hsi", "tolerance", "min_area", "colour_class"});
    return t;
}

void readOutputs(Section& s, Config& c) {
    if (const toml::table* t = s.table("can")) {
        Section o(s.file(), *t, "output.can");
        c.can.enabled = o.boolean("enabled", true);
        c.can.interface = o.string("interface", "can0");
        if (c.can.interface.size() > 15)
            o.fail(t->get("interface")->source(), "output.can.interface", "expected a network interface name of at most 15 characters");
        c.can.node = int(o.integer("node", 1, 0, 15));
        c.can.queueDepth = int(o.integer("queue_depth", 64, 1, 4096));
        o.finish({"enabled", "interface", "node", "queue_depth"});
    }
    if (const toml::table* t = s.table("serial")) {
        Section o(s.file(), *t, "output.serial");
        c.serial.enabled = o.boolean("enabled", true);
        c.serial.device = o.string("device", "", true);
        static const std::set<int64_t> kBauds = {9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600, 1000000, 2000000};
        const int64_t baud = o.integer("baud", 115200, 1, 4'000'000);
        if (!kBauds.count(baud))
            o.fail(t->get("baud")->source(), "output.serial.baud", "expected a standard baud rate (9600 ... 2000000), got " + std::to_string(baud));
        c.serial.baud = int(baud);
        o.finish({"enabled", "device", "baud"});
    }
    if (const toml::table* t = s.table("jsonl")) {
        Section o(s.file(), *t, "output.jsonl");
        c.jsonl.enabled = o.boolean("enabled", true);
        c.jsonl.path = resolve(s.file(), o.string("path", "-"));
        o.finish({"enabled", "path"});
    }
    s.finish({"can", "serial", "jsonl"});
}

Config fromTable(const toml::table& root, const std::string& file) {
    Config c;
    c.file = file;
    Section top(file, root, "");
    if (const toml::table* d = top.table("daemon")) {
        Section s(file, *d, "daemon");
        c.profile = Profile(s.choice("profile", {"track", "servo", "mocap"}, 0));
        static const LogLevel kLevels[] = {LogLevel::kError, LogLevel::kWarning, LogLevel::kNotice, LogLevel::kInfo, LogLevel::kDebug};
        c.logLevel = kLevels[s.choice("log_level", {"error", "warning", "notice", "info", "debug"}, 3)];
        c.realtimePriority = int(s.integer("realtime_priority", 0, 0, 99));
        c.processingCpu = int(s.integer("processing_cpu", -1, -1, 1023));
        c.outputCpu = int(s.integer("output_cpu", -1, -1, 1023));
        c.queueDepth = int(s.integer("queue_depth", 2, 1, 16));
        c.statusIntervalMs = int(s.integer("status_interval_ms", 1000, 50, 60000));
        c.statusFile = resolve(file, s.string("status_file", ""));
        c.pairToleranceNs = s.integer("pair_tolerance_us", 5000, 0, 1'000'000) * 1000;
        s.finish({"profile", "log_level", "realtime_priority", "processing_cpu", "output_cpu",
                  "queue_depth", "status_interval_ms", "status_file", "pair_tolerance_us"});
    }

    const toml::node& cams = top.require("camera", "two [[camera]] tables (left, then right)");
    const toml::array* camArray = cams.as_array();
    if (!camArray || !camArray->is_array_of_tables() || camArray->size() != 2)
        top.fail(cams.source(), "camera", std::string("expected exactly two [[camera]] tables (left, then right), got ") +
                 (camArray ? std::to_string(camArray->size()) + " entries" : describe(cams)));
    for (size_t i = 0; i < 2; ++i) {
        Section s(file, *camArray->get(i)->as_table(), "camera[" + std::to_string(i) + "]");
        c.cameras[i] = readCamera(s);
    }
    if (c.cameras[0].name == c.cameras[1].name)
        top.fail(camArray->get(1)->source(), "camera[1].name", "expected a name different from camera[0]'s, got \"" + c.cameras[1].name + '"');

    const toml::table* cal = top.table("calibration");
    if (!cal) top.failHere("missing table [calibration]: expected file = \"<stereo calibration .yml/.xml>\"");
    {
        Section s(file, *cal, "calibration");
        c.calibrationFile = resolve(file, s.string("file", "", true));
        s.finish({"file"});
        if (!std::ifstream(c.calibrationFile))
            s.fail(cal->get("file")->source(), "calibration.file", "cannot read \"" + c.calibrationFile + "\": expected a readable stereo calibration file");
    }

    if (const toml::node* tg = top.find("target")) {
        const toml::array* a = tg->as_array();
        if (!a || !a->is_array_of_tables())
            top.fail(tg->source(), "target", "expected [[target]] tables, got " + describe(*tg));
        if (a->size() > size_t(kMaxTargets))
            top.fail(tg->source(), "target", "expected at most " + std::to_string(kMaxTargets) + " targets, got " + std::to_string(a->size()));
        for (size_t i = 0; i < a->size(); ++i) {
            Section s(file, *a->get(i)->as_table(), "target[" + std::to_string(i) + "]");
            c.targets.push_back(readTarget(s));
            for (size_t j = 0; j < i; ++j)
                if (c.targets[j].name == c.targets[i].name)
                    s.fail(a->get(i)->source(), "target[" + std::to_string(i) + "].name", "expected a unique name; \"" + c.targets[i].name + "\" is also target[" + std::to_string(j) + "]");
        }
    }
    if (c.targets.empty()) top.failHere("no [[target]]: expected at least one target with a name and a colour");

    if (const toml::table* out = top.table("output")) {
        Section s(file, *out, "output");
        readOutputs(s, c);
    }
    if (!c.can.enabled && !c.serial.enabled && !c.jsonl.enabled)
        top.failHere("no output enabled: expected at least one of [output.can], [output.serial], [output.jsonl]");
    top.finish({"daemon", "camera", "calibration", "target", "output"});
    return c;
}

}  // namespace

Config parseConfig(std::string_view text, const std::string& name) {
    try {
        const toml::table root = toml::parse(text, name);
        return fromTable(root, name);
    } catch (const toml::parse_error& e) {
        std::ostringstream s;
        s << name << ':' << e.source().begin.line << ':' << e.source().begin.column
          << ": TOML syntax: " << e.description();
        throw ConfigError(s.str());
    }
}

Config loadConfig(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw ConfigError(path + ": cannot open: expected a readable TOML configuration file");
    std::ostringstream text;
    text << in.rdbuf();
    return parseConfig(text.str(), path);
}

std::vector<std::string> restartNeeded(const Config& a, const Config& b) {
    std::vector<std::string> why;
    for (int i = 0; i < 2; ++i) {
        const CameraConfig &x = a.cameras[i], &y = b.cameras[i];
        if (x.name != y.name || x.kind != y.kind || x.device != y.device || x.width != y.width ||
            x.height != y.height || x.format != y.format || x.fps != y.fps ||
            x.buffers != y.buffers || x.cpu != y.cpu || x.frames != y.frames || x.loop != y.loop ||
            x.pattern != y.pattern || x.preload != y.preload || x.discs != y.discs || x.paced != y.paced)
            why.push_back("camera[" + std::to_string(i) + "]");
    }
    if (a.calibrationFile != b.calibrationFile) why.push_back("calibration");
    if (a.can.enabled != b.can.enabled || a.can.interface != b.can.interface) why.push_back("output.can");
    if (a.serial.enabled != b.serial.enabled || a.serial.device != b.serial.device || a.serial.baud != b.serial.baud)
        why.push_back("output.serial");
    if (a.jsonl.enabled != b.jsonl.enabled || a.jsonl.path != b.jsonl.path) why.push_back("output.jsonl");
    if (a.realtimePriority != b.realtimePriority || a.processingCpu != b.processingCpu ||
        a.outputCpu != b.outputCpu || a.queueDepth != b.queueDepth)
        why.push_back("daemon threads");
    return why;
}

const char* toString(CameraKind kind) {
    static const char* const kNames[] = {"v4l2", "libcamera", "aravis", "replay", "test-pattern"};
    return kNames[int(kind)];
}
const char* toString(Profile profile) {
    static const char* const kNames[] = {"track", "servo", "mocap"};
    return kNames[int(profile)];
}

}  // namespace st
