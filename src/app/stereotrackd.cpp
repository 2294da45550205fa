// stereotrackd: the tracking service. Reads its configuration, runs the pipeline
// (capture -> pairing -> vision/track/stereo -> outputs) and talks to systemd.
// Exit codes: 0 stopped by SIGTERM/SIGINT (or end of a finite input with --exit-at-end),
// 1 runtime failure (a camera or output could not be opened), 2 usage, 78 (EX_CONFIG)
// invalid configuration: the unit's RestartPreventExitStatus keeps a bad file from
// restarting the service in a loop.
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <unistd.h>

#include "app/config.h"
#include "app/log.h"
#include "app/notify.h"
#include "app/stages.h"
#include "app/version.h"
#include "core/clock.h"

namespace {

constexpr int kExitConfig = 78;

const char kUsage[] =
    "usage: stereotrackd [--config FILE] [--check] [--exit-at-end]\n"
    "       stereotrackd --help | --version\n"
    "\n"
    "Runs the stereo tracking pipeline described by FILE (default\n"
    "/etc/stereotrack/stereotrackd.toml) until SIGTERM.\n"
    "  --config FILE  configuration file (TOML)\n"
    "  --check        validate the configuration and exit (0 valid, 78 invalid)\n"
    "  --exit-at-end  exit when finite inputs (replay, test pattern) end\n"
    "Signals: SIGHUP reloads the configuration (targets, log level, status interval;\n"
    "other changes need a restart), SIGUSR1 logs a status dump, SIGTERM stops.\n";

void writeStatusFile(const std::string& path, const std::string& json) {
    if (path.empty()) return;
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::trunc);
        if (!out) return;
        out << json << '\n';
    }
    if (rename(tmp.c_str(), path.c_str()) != 0) unlink(tmp.c_str());
}

}  // namespace

int main(int argc, char** argv) {
    std::string configPath = "/etc/stereotrack/stereotrackd.toml";
    bool checkOnly = false, exitAtEnd = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            fputs(kUsage, stdout);
            return 0;
        } else if (a == "--version") {
            printf("stereotrackd %s\n", st::kVersion);
            return 0;
        } else if (a == "--config" && i + 1 < argc) {
            configPath = argv[++i];
        } else if (a.rfind("--config=", 0) == 0) {
            configPath = a.substr(9);
        } else if (a == "--check") {
            checkOnly = true;
        } else if (a == "--exit-at-end") {
            exitAtEnd = true;
        } else {
            fprintf(stderr, "stereotrackd: unknown argument '%s'\n%s", a.c_str(), kUsage);
            return 2;
        }
    }

    st::Config config;
    try {
        config = st::loadConfig(configPath);
    } catch (const st::ConfigError& e) {
        ST_LOG_ERROR("%s", e.what());
        return kExitConfig;
    }
    st::setLogLevel(config.logLevel);
    if (checkOnly) {
        printf("%s: valid\n", configPath.c_str());
        return 0;
    }

    // Signals are taken synchronously by this thread only: block them before any
    // pipeline thread exists so that every thread inherits the mask.
    sigset_t signals;
    sigemptyset(&signals);
    for (int s : {SIGTERM, SIGINT, SIGHUP, SIGUSR1}) sigaddset(&signals, s);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    signal(SIGPIPE, SIG_IGN);

    std::string error;
    auto sources = st::makeSources(config, error);
    if (!sources[0]) {
        ST_LOG_ERROR("%s", error.c_str());
        return 1;
    }
    auto processor = st::makeProcessor(config, error);
    if (!processor) {
        ST_LOG_ERROR("%s", error.c_str());
        return 1;
    }
    auto sinks = st::makeSinks(config, error);
    if (sinks.empty()) {
        ST_LOG_ERROR("%s", error.c_str());
        return 1;
    }
    st::Pipeline pipeline(st::pipelineOptions(config), std::move(sources), std::move(processor),
                          std::move(sinks));
    if (const int r = pipeline.start(); r < 0) {
        for (int side = 0; side < 2; ++side)
            if (const std::string why = st::startError(pipeline.source(side)); !why.empty())
                ST_LOG_ERROR("camera[%d] (%s): %s", side, config.cameras[size_t(side)].name.c_str(), why.c_str());
        ST_LOG_ERROR("cannot start the cameras: %s", strerror(-r));
        return 1;
    }

    st::SystemdNotifier notifier;
    notifier.ready();
    ST_LOG_NOTICE("started: profile %s, cameras %s (%s) and %s (%s), %zu targets%s",
                  st::toString(config.profile), config.cameras[0].name.c_str(),
                  st::toString(config.cameras[0].kind), config.cameras[1].name.c_str(),
                  st::toString(config.cameras[1].kind), config.targets.size(),
                  notifier.watchdogUs() ? ", watchdog on" : "");

    // The watchdog is fed only while pose batches keep coming out: a stalled pipeline
    // (cameras gone, a stage hung) lets systemd restart the service.
    const int64_t watchdogNs = notifier.watchdogUs() * 1000;
    const int64_t petNs = watchdogNs > 0 ? watchdogNs / 2 : INT64_MAX;
    int64_t nextStatus = st::monotonicNs();
    int64_t nextPet = st::monotonicNs();
    st::PipelineStats lastStats = pipeline.stats();
    int64_t lastStatsNs = st::monotonicNs();
    uint64_t batchesAtLastPet = 0;
    int exitCode = 0;

    for (;;) {
        const int64_t now = st::monotonicNs();
        const int64_t wakeAt = std::min(nextStatus, nextPet);
        const int64_t waitNs = std::max<int64_t>(wakeAt - now, 1'000'000);
        timespec timeout{time_t(waitNs / 1'000'000'000), long(waitNs % 1'000'000'000)};
        const int sig = sigtimedwait(&signals, nullptr, &timeout);
        if (sig == SIGTERM || sig == SIGINT) {
            ST_LOG_NOTICE("stopping (%s)", strsignal(sig));
            break;
        }
        if (sig == SIGHUP) {
            notifier.reloading();
            try {
                st::Config next = st::loadConfig(configPath);
                for (const auto& what : st::restartNeeded(config, next))
                    ST_LOG_WARNING("reload: %s changed; that takes effect after a restart", what.c_str());
                auto newProcessor = st::makeProcessor(next, error);
                if (!newProcessor) throw st::ConfigError(error);
                pipeline.replaceProcessor(std::move(newProcessor));
                config.targets = next.targets;
                config.logLevel = next.logLevel;
                config.statusIntervalMs = next.statusIntervalMs;
                config.statusFile = next.statusFile;
                st::setLogLevel(config.logLevel);
                ST_LOG_NOTICE("reloaded %s: %zu targets", configPath.c_str(), config.targets.size());
            } catch (const st::ConfigError& e) {
                ST_LOG_ERROR("reload refused, keeping the running configuration: %s", e.what());
            }
            notifier.ready();
            nextStatus = 0;
        }
        if (sig == SIGUSR1) ST_LOG_NOTICE("status %s", st::statusJson(pipeline.stats(), 0).c_str());

        const int64_t t = st::monotonicNs();
        if (t >= nextPet) {
            const st::PipelineStats s = pipeline.stats();
            if (s.batchesOut > batchesAtLastPet && t - s.lastOutputNs < petNs) notifier.watchdog();
            batchesAtLastPet = s.batchesOut;
            nextPet = t + (petNs == INT64_MAX ? INT64_MAX / 2 : petNs);
        }
        if (t >= nextStatus) {
            const st::PipelineStats s = pipeline.stats();
            const double seconds = double(t - lastStatsNs) / 1e9;
            notifier.status(st::statusLine(s, lastStats, seconds));
            writeStatusFile(config.statusFile,
                            st::statusJson(s, seconds > 0 ? double(s.batchesOut - lastStats.batchesOut) / seconds : 0));
            lastStats = s;
            lastStatsNs = t;
            nextStatus = t + int64_t(config.statusIntervalMs) * 1'000'000;
        }
        if (exitAtEnd && pipeline.finished()) {
            ST_LOG_NOTICE("inputs ended");
            break;
        }
    }
    notifier.stopping();
    pipeline.stop();
    const st::PipelineStats s = pipeline.stats();
    ST_LOG_NOTICE("stopped after %llu pairs; latency p50 %.3f ms p99 %.3f ms",
                  (unsigned long long)s.pairs, double(s.latencyP50Ns) / 1e6, double(s.latencyP99Ns) / 1e6);
    return exitCode;
}
