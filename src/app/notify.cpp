#include "app/notify.h"

#include <cstdio>
#include <string>
#include <systemd/sd-daemon.h>

#include "app/log.h"
#include "core/clock.h"

namespace st {

SystemdNotifier::SystemdNotifier() {
    uint64_t usec = 0;
    if (sd_watchdog_enabled(0, &usec) > 0) watchdogUs_ = int64_t(usec);
}

void SystemdNotifier::send(const char* text) {
    const int r = sd_notify(0, text);
    if (r < 0) ST_LOG_DEBUG("sd_notify failed: %d", r);
}

void SystemdNotifier::ready() { send("READY=1"); }
void SystemdNotifier::stopping() { send("STOPPING=1"); }
void SystemdNotifier::watchdog() { send("WATCHDOG=1"); }

void SystemdNotifier::reloading() {
    char text[64];
    snprintf(text, sizeof text, "RELOADING=1\nMONOTONIC_USEC=%lld", (long long)(monotonicNs() / 1000));
    send(text);
}

void SystemdNotifier::status(std::string_view text) {
    std::string message = "STATUS=";
    message.append(text);
    send(message.c_str());
}

}  // namespace st
