#pragma once

#include "app/config.h"

namespace st {

// Log lines go to stderr. Under systemd (JOURNAL_STREAM set) or when stderr is not a
// terminal each line starts with its syslog priority in angle brackets ("<3>" error,
// "<4>" warning, "<6>" info, ...), which journald turns into the entry's priority.
// One write() per line, formatted into a stack buffer: safe from any thread and cheap
// enough for the pipeline threads' rare messages (never call it per pixel).
void setLogLevel(LogLevel level);
LogLevel logLevel();
void setLogPrefixes(bool on);  // overrides the automatic choice

[[gnu::format(printf, 2, 3)]] void logf(LogLevel level, const char* format, ...);

#define ST_LOG_ERROR(...) ::st::logf(::st::LogLevel::kError, __VA_ARGS__)
#define ST_LOG_WARNING(...) ::st::logf(::st::LogLevel::kWarning, __VA_ARGS__)
#define ST_LOG_NOTICE(...) ::st::logf(::st::LogLevel::kNotice, __VA_ARGS__)
#define ST_LOG_INFO(...) ::st::logf(::st::LogLevel::kInfo, __VA_ARGS__)
#define ST_LOG_DEBUG(...) ::st::logf(::st::LogLevel::kDebug, __VA_ARGS__)

}  // namespace st
