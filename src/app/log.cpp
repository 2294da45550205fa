#include "app/log.h"

#include <atomic>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>

namespace st {
namespace {

std::atomic<int> gLevel{int(LogLevel::kInfo)};
// -1: decide on first use
std::atomic<int> gPrefixes{-1};

bool prefixes() {
    int p = gPrefixes.load(std::memory_order_relaxed);
    if (p < 0) {
        p = (getenv("JOURNAL_STREAM") != nullptr || !isatty(STDERR_FILENO)) ? 1 : 0;
        gPrefixes.store(p, std::memory_order_relaxed);
    }
    return p == 1;
}

const char* levelWord(LogLevel level) {
    switch (level) {
        case LogLevel::kError: return "error: ";
        case LogLevel::kWarning: return "warning: ";
        default: return "";
    }
}

}  // namespace

void setLogLevel(LogLevel level) { gLevel.store(int(level), std::memory_order_relaxed); }
LogLevel logLevel() { return LogLevel(gLevel.load(std::memory_order_relaxed)); }
void setLogPrefixes(bool on) { gPrefixes.store(on ? 1 : 0, std::memory_order_relaxed); }

void logf(LogLevel level, const char* format, ...) {
    if (int(level) > gLevel.load(std::memory_order_relaxed)) return;
    char line[1024];
    int n = prefixes() ? snprintf(line, sizeof line, "<%d>", int(level))
                       : snprintf(line, sizeof line, "%s", levelWord(level));
    va_list args;
    va_start(args, format);
    const int m = vsnprintf(line + n, sizeof line - size_t(n) - 1, format, args);
    va_end(args);
    n = m < 0 ? n : std::min<int>(n + m, int(sizeof line) - 2);
    line[n++] = '\n';
    // Best effort: a full pipe must not stop the daemon.
    ssize_t ignored = write(STDERR_FILENO, line, size_t(n));
    (void)ignored;
}

}  // namespace st
