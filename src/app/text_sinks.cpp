#include "app/text_sinks.h"

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace st {

const char kCsvHeader[] =
    "pair,time_s,left_seq,right_seq,target,state,confidence,x_m,y_m,z_m,left_u,left_v,right_u,right_v\n";

const char* toString(PoseState state) {
    static const char* const kNames[] = {"lost", "acquiring", "tracked", "predicted", "merged"};
    return unsigned(state) < 5 ? kNames[unsigned(state)] : "invalid";
}

namespace {

// Appends printf output, stopping (truncating) at the capacity instead of overflowing.
class Writer {
public:
    Writer(char* out, size_t capacity) : out_(out), capacity_(capacity) {}
    [[gnu::format(printf, 2, 3)]] void add(const char* format, ...) {
        if (used_ >= capacity_) return;
        va_list args;
        va_start(args, format);
        const int n = vsnprintf(out_ + used_, capacity_ - used_, format, args);
        va_end(args);
        used_ = n < 0 ? capacity_ : std::min(capacity_, used_ + size_t(n));
    }
    size_t used() const { return used_; }

private:
    char* out_;
    size_t capacity_;
    size_t used_ = 0;
};

void jsonString(Writer& w, const char* s) {
    w.add("\"");
    for (; *s; ++s) {
        if (*s == '"' || *s == '\\') w.add("\\%c", *s);
        else if (uint8_t(*s) < 0x20) w.add("\\u%04x", unsigned(uint8_t(*s)));
        else w.add("%c", *s);
    }
    w.add("\"");
}

class TextSink : public PoseSink {
public:
    TextSink(TextFormat format, int fd, bool owned, std::string name)
        : format_(format), fd_(fd), owned_(owned), name_(std::move(name)) {}
    ~TextSink() override {
        if (owned_) close(fd_);
    }
    int write(const PoseBatch& batch) override {
        size_t n = 0;
        if (format_ == TextFormat::kCsv && !headerDone_) {
            n = strlen(kCsvHeader);
            memcpy(buffer_, kCsvHeader, n);
            headerDone_ = true;
        }
        n += format_ == TextFormat::kJsonl ? formatJsonl(batch, buffer_ + n, sizeof buffer_ - n)
                                           : formatCsv(batch, buffer_ + n, sizeof buffer_ - n);
        size_t done = 0;
        while (done < n) {
            const ssize_t r = ::write(fd_, buffer_ + done, n - done);
            if (r < 0) {
                if (errno == EINTR) continue;
                return -errno;
            }
            done += size_t(r);
        }
        return 0;
    }
    std::string_view name() const override { return name_; }

private:
    TextFormat format_;
    int fd_;
    bool owned_;
    std::string name_;
    bool headerDone_ = false;
    char buffer_[32768];
};

}  // namespace

size_t formatJsonl(const PoseBatch& b, char* out, size_t capacity) {
    Writer w(out, capacity - 1);
    w.add("{\"pair\":%llu,\"t\":%.6f,\"left_seq\":%llu,\"right_seq\":%llu,\"targets\":[",
          (unsigned long long)b.pairSequence, double(b.timestampNs) / 1e9,
          (unsigned long long)b.leftSequence, (unsigned long long)b.rightSequence);
    for (int i = 0; i < b.count; ++i) {
        const TargetPose& t = b.targets[size_t(i)];
        w.add(i ? ",{\"name\":" : "{\"name\":");
        jsonString(w, t.name.data());
        w.add(",\"state\":\"%s\",\"confidence\":%.3f,\"position\":", toString(t.state), double(t.confidence));
        if (t.hasPosition)
            w.add("[%.5f,%.5f,%.5f]", double(t.position[0]), double(t.position[1]), double(t.position[2]));
        else
            w.add("null");
        w.add(",\"left\":");
        if (t.seenLeft) w.add("[%.2f,%.2f]", double(t.left[0]), double(t.left[1]));
        else w.add("null");
        w.add(",\"right\":");
        if (t.seenRight) w.add("[%.2f,%.2f]", double(t.right[0]), double(t.right[1]));
        else w.add("null");
        w.add("}");
    }
    w.add("]}");
    size_t n = w.used();
    out[n++] = '\n';
    return n;
}

size_t formatCsv(const PoseBatch& b, char* out, size_t capacity) {
    Writer w(out, capacity);
    for (int i = 0; i < b.count; ++i) {
        const TargetPose& t = b.targets[size_t(i)];
        w.add("%llu,%.6f,%llu,%llu,%s,%s,%.3f,", (unsigned long long)b.pairSequence,
              double(b.timestampNs) / 1e9, (unsigned long long)b.leftSequence,
              (unsigned long long)b.rightSequence, t.name.data(), toString(t.state), double(t.confidence));
        if (t.hasPosition)
            w.add("%.5f,%.5f,%.5f,", double(t.position[0]), double(t.position[1]), double(t.position[2]));
        else
            w.add(",,,");
        if (t.seenLeft) w.add("%.2f,%.2f,", double(t.left[0]), double(t.left[1]));
        else w.add(",,");
        if (t.seenRight) w.add("%.2f,%.2f\n", double(t.right[0]), double(t.right[1]));
        else w.add(",\n");
    }
    return w.used();
}

std::unique_ptr<PoseSink> openTextSink(TextFormat format, const std::string& path, std::string& error) {
    const char* kind = format == TextFormat::kJsonl ? "jsonl" : "csv";
    if (path == "-") return std::make_unique<TextSink>(format, STDOUT_FILENO, false, std::string(kind) + ":stdout");
    const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        error = path + ": cannot open for writing: " + strerror(errno);
        return nullptr;
    }
    return std::make_unique<TextSink>(format, fd, true, std::string(kind) + ":" + path);
}

}  // namespace st
