#pragma once

#include <cstdint>
#include <string_view>

namespace st {

// The service manager's notification protocol (sd_notify(3)) through libsystemd.
// Without NOTIFY_SOCKET in the environment every call does nothing, so the daemon
// runs the same from a shell.
class SystemdNotifier {
public:
    SystemdNotifier();

    void ready();
    void reloading();  // RELOADING=1 with MONOTONIC_USEC, as systemd 253+ expects
    void stopping();
    void watchdog();
    void status(std::string_view text);

    // The watchdog period the manager asked for (WATCHDOG_USEC), 0 when disabled.
    int64_t watchdogUs() const { return watchdogUs_; }

private:
    void send(const char* text);
    int64_t watchdogUs_ = 0;
};

}  // namespace st
