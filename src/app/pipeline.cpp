#include "app/pipeline.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <pthread.h>
#include <fcntl.h>
#include <linux/futex.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "app/log.h"
#include "core/clock.h"

namespace st {

namespace {
PairingConfig pairingConfig(const PipelineOptions& options) {
    PairingConfig c;
    c.mode = PairingMode::kAuto;
    c.toleranceNs = options.pairToleranceNs;
    c.queueDepth = std::clamp(options.pairerDepth, 1, StereoPairer::kMaxQueueDepth);
    return c;
}
}  // namespace

Pipeline::Pipeline(const PipelineOptions& options,
                   std::array<std::unique_ptr<FrameSource>, 2> sources,
                   std::unique_ptr<PairProcessor> processor,
                   std::vector<std::unique_ptr<PoseSink>> sinks)
    : options_(options),
      processor_(std::move(processor)),
      sinks_(std::move(sinks)),
      toOutput_(size_t(options.outputQueueDepth)),
      pairer_(pairingConfig(options), [this](StereoSide side, const Frame& f) { giveBack(int(side), f); }),
      sinkWritten_(std::make_unique<std::atomic<uint64_t>[]>(sinks_.size() + 1)),
      sinkErrors_(std::make_unique<std::atomic<uint64_t>[]>(sinks_.size() + 1)) {
    for (int i = 0; i < 2; ++i) cameras_[i] = std::make_unique<Camera>(std::move(sources[i]), options.queueDepth);
}

Pipeline::~Pipeline() {
    stop();
    delete pendingProcessor_.exchange(nullptr);
    delete retiredProcessor_.exchange(nullptr);
}

int Pipeline::start() {
    for (int i = 0; i < 2; ++i) {
        const int r = cameras_[i]->source->start();
        if (r < 0) {
            ST_LOG_ERROR("camera %.*s: cannot start: %s", int(cameras_[i]->source->name().size()),
                         cameras_[i]->source->name().data(), strerror(-r));
            for (int j = 0; j < i; ++j) cameras_[j]->source->stop();
            return r;
        }
    }
    started_ = true;
    stopRequested_ = false;
    for (int i = 0; i < 2; ++i) {
        cameras_[i]->running = true;
        cameras_[i]->thread = std::thread([this, i] { captureLoop(i); });
    }
    processingThread_ = std::thread([this] { processingLoop(); });
    outputThread_ = std::thread([this] { outputLoop(); });
    return 0;
}

// Producers bump a counter and wake the consumer; a consumer with nothing to do sleeps
// on the counter (a futex) instead of polling, so idle threads cost nothing and a new
// item is picked up within a wake-up latency. The futex directly, not atomic::wait():
// the output thread's sleep needs a timeout (heartbeats go out without frames too).
namespace {
static_assert(sizeof(std::atomic<uint32_t>) == sizeof(uint32_t) && std::atomic<uint32_t>::is_always_lock_free);
uint32_t* futexWord(std::atomic<uint32_t>& a) { return reinterpret_cast<uint32_t*>(&a); }
}  // namespace

void Pipeline::wake(std::atomic<uint32_t>& counter) {
    counter.fetch_add(1, std::memory_order_release);
    syscall(SYS_futex, futexWord(counter), FUTEX_WAKE_PRIVATE, 1, nullptr, nullptr, 0);
}

void Pipeline::sleepUntilWoken(std::atomic<uint32_t>& counter, uint32_t seen, int64_t timeoutNs) {
    if (stopRequested_.load(std::memory_order_relaxed)) return;
    // Returns at once when the counter has moved on from `seen` (EAGAIN); a spurious
    // return is harmless, every caller re-checks its queue.
    const timespec ts{time_t(timeoutNs / 1'000'000'000), long(timeoutNs % 1'000'000'000)};
    syscall(SYS_futex, futexWord(counter), FUTEX_WAIT_PRIVATE, seen, timeoutNs >= 0 ? &ts : nullptr, nullptr, 0);
}

void Pipeline::stop() {
    if (!started_) return;
    stopRequested_ = true;
    wake(processingWake_);
    wake(outputWake_);
    if (processingThread_.joinable()) processingThread_.join();
    if (outputThread_.joinable()) outputThread_.join();
    for (auto& c : cameras_)
        if (c->thread.joinable()) c->thread.join();
    for (auto& c : cameras_) c->source->stop();
    started_ = false;
}

void Pipeline::replaceProcessor(std::unique_ptr<PairProcessor> processor) {
    delete retiredProcessor_.exchange(nullptr);
    delete pendingProcessor_.exchange(processor.release());
}

void Pipeline::applyThreadSettings(const char* name, int cpu) {
    pthread_setname_np(pthread_self(), name);
    if (cpu >= 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(cpu, &set);
        const int r = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
        if (r != 0) ST_LOG_WARNING("%s: cannot pin to CPU %d: %s", name, cpu, strerror(r));
    }
    if (options_.realtimePriority > 0) {
        sched_param param{};
        param.sched_priority = options_.realtimePriority;
        const int r = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
        if (r != 0)
            ST_LOG_WARNING("%s: cannot use SCHED_FIFO priority %d: %s (needs CAP_SYS_NICE or "
                           "LimitRTPRIO); running at normal priority", name, options_.realtimePriority,
                           strerror(r));
    }
}

// Capture thread: the only user of its FrameSource. Hands frames to processing and
// releases the ones that come back or that a full queue pushed out.
void Pipeline::captureLoop(int side) {
    Camera& cam = *cameras_[side];
    applyThreadSettings(side == 0 ? "st-capture-l" : "st-capture-r", options_.captureCpu[side]);
    Frame frame;
    // Lossless replay: never more frames out than processing can hold, so the source
    // always has a buffer for the next one and drops nothing.
    const int maxOutstanding = options_.queueDepth + options_.pairerDepth;
    int outstanding = 0;
    while (!stopRequested_.load(std::memory_order_relaxed)) {
        Frame done;
        while (cam.returned.pop(done)) {
            cam.source->release(done);
            --outstanding;
        }
        if (!cam.running.load(std::memory_order_relaxed)) {
            // end of a finite stream: keep releasing returned frames until stopped
            struct timespec ts{0, 2'000'000};
            nanosleep(&ts, nullptr);
            continue;
        }
        if (options_.lossless &&
            (outstanding >= maxOutstanding || cam.toProcessing.size() >= cam.toProcessing.capacity())) {
            struct timespec ts{0, 20'000};
            nanosleep(&ts, nullptr);
            continue;
        }
        const int r = cam.source->next(frame, options_.nextTimeoutMs);
        if (r == 0) {
            if (frame.handoverNs == 0) frame.handoverNs = monotonicNs();
            cam.deviceLost.store(false, std::memory_order_relaxed);
            cam.lastFrameNs.store(frame.handoverNs, std::memory_order_relaxed);
            ++outstanding;
            if (auto dropped = cam.toProcessing.push(frame)) {
                cam.source->release(*dropped);
                --outstanding;
            }
            wake(processingWake_);
        } else if (r == -EPIPE) {
            cam.running.store(false, std::memory_order_release);
            wake(processingWake_);
        } else if (r == -ENODEV) {
            if (!cam.deviceLost.exchange(true))
                ST_LOG_WARNING("camera %.*s: device lost; reconnecting", int(cam.source->name().size()),
                               cam.source->name().data());
        } else if (r != -ETIMEDOUT) {
            ST_LOG_DEBUG("camera %.*s: next() = %d", int(cam.source->name().size()), cam.source->name().data(), r);
        }
    }
    // Processing has stopped (it is joined first): everything still queued comes back here.
    Frame rest;
    while (cam.toProcessing.pop(rest)) cam.source->release(rest);
    while (cam.returned.pop(rest)) cam.source->release(rest);
}

void Pipeline::giveBack(int side, const Frame& frame) {
    // The return queue holds more than can be outstanding, so it never drops.
    if (auto lost = cameras_[side]->returned.push(frame))
        ST_LOG_ERROR("internal: frame return queue overflow");
}

// Processing thread: the StereoPairer matches the two cameras' frames (by trigger
// count where both carry one, else by nearest timestamp) and the processor turns each
// pair into poses. Live, only the newest pair is processed and older ones are skipped
// (latency beats completeness); lossless replay processes every pair and never lets a
// side run so far ahead that the pairer would have to give its frames up.
void Pipeline::processingLoop() {
    applyThreadSettings("st-process", options_.processingCpu);
    PoseBatch batch;
    uint64_t sequence = 0;
    std::array<bool, 2> endSignalled{false, false};
    uint32_t seen = processingWake_.load(std::memory_order_acquire);
    StereoPair pair, newer;
    while (!stopRequested_.load(std::memory_order_relaxed)) {
        if (PairProcessor* p = pendingProcessor_.exchange(nullptr)) {
            delete retiredProcessor_.exchange(processor_.release());
            processor_.reset(p);
        }
        bool progress = false;
        for (int side = 0; side < 2; ++side) {
            const auto s = StereoSide(side);
            Frame f;
            // lossless: a pair is taken before the next frame may form another, and a
            // side never queues more than the pairer holds
            while ((!options_.lossless ||
                    (pairer_.queued(s) < pairer_.config().queueDepth && pairer_.pendingPairs() == 0)) &&
                   cameras_[side]->toProcessing.pop(f)) {
                pairer_.push(s, f);
                progress = true;
            }
            if (!endSignalled[size_t(side)] && !cameras_[side]->running.load(std::memory_order_acquire) &&
                cameras_[side]->toProcessing.size() == 0) {
                pairer_.endOfStream(s);
                endSignalled[size_t(side)] = true;
                progress = true;
            }
        }
        while (pairer_.popPair(pair)) {
            progress = true;
            if (!options_.lossless) {
                while (pairer_.popPair(newer)) {
                    giveBack(0, pair.left);
                    giveBack(1, pair.right);
                    pairsSkipped_.fetch_add(1, std::memory_order_relaxed);
                    pair = newer;
                }
            }
            const int64_t t0 = monotonicNs();
            batch.count = 0;
            batch.pairSequence = sequence++;
            batch.leftSequence = pair.left.sequence;
            batch.rightSequence = pair.right.sequence;
            batch.timestampNs = pair.left.timestampNs;
            batch.handoverNs = std::min(pair.left.handoverNs, pair.right.handoverNs);
            if (processor_) processor_->process(pair.left, pair.right, batch);
            batch.processedNs = monotonicNs();
            processTime_.record(batch.processedNs - t0);
            pairs_.fetch_add(1, std::memory_order_relaxed);
            lastPairNs_.store(batch.processedNs, std::memory_order_relaxed);
            while (options_.lossless && toOutput_.size() >= toOutput_.capacity() &&
                   !stopRequested_.load(std::memory_order_relaxed)) {
                struct timespec ts{0, 20'000};
                nanosleep(&ts, nullptr);
            }
            (void)toOutput_.push(batch);  // a dropped batch is counted by the queue
            wake(outputWake_);
            giveBack(0, pair.left);
            giveBack(1, pair.right);
        }
        const PairingCounters& pc = pairer_.counters();
        unpaired_.store(pc.unpaired[0] + pc.unpaired[1], std::memory_order_relaxed);
        pairsDropped_.store(pc.pairsDropped, std::memory_order_relaxed);
        if (endSignalled[0] && endSignalled[1] && pairer_.pendingPairs() == 0 &&
            !processingDone_.load(std::memory_order_relaxed)) {
            pairer_.flush();  // both inputs are over: what still waits can never pair
            unpaired_.store(pc.unpaired[0] + pc.unpaired[1], std::memory_order_relaxed);
            pairsDropped_.store(pc.pairsDropped, std::memory_order_relaxed);
            processingDone_.store(true, std::memory_order_release);
            wake(outputWake_);
        }
        if (!progress) sleepUntilWoken(processingWake_, seen);
        seen = processingWake_.load(std::memory_order_acquire);
    }
    pairer_.flush();
}

LinkHealth Pipeline::linkHealth(int64_t nowNs) const {
    LinkHealth h;
    for (size_t i = 0; i < 2; ++i) {
        const Camera& c = *cameras_[i];
        const int64_t last = c.lastFrameNs.load(std::memory_order_relaxed);
        h.cameraStreaming[i] = last != 0 && nowNs - last < LinkHealth::kStreamingNs;
        h.cameraLost[i] = c.deviceLost.load(std::memory_order_relaxed);
        // The queues' counters only: they are atomics, a source's counters belong to its
        // capture thread (the status dump reads those once a second).
        h.framesDropped += c.toProcessing.drops();
    }
    const int64_t pair = lastPairNs_.load(std::memory_order_relaxed);
    h.pairing = pair != 0 && nowNs - pair < LinkHealth::kStreamingNs;
    h.framesDropped += toOutput_.drops() + pairsDropped_.load(std::memory_order_relaxed);
    return h;
}

void Pipeline::tickSinks(int64_t nowNs) {
    const LinkHealth health = linkHealth(nowNs);
    for (size_t i = 0; i < sinks_.size(); ++i)
        if (sinks_[i]->tick(health, nowNs) < 0) sinkErrors_[i].fetch_add(1, std::memory_order_relaxed);
}

void Pipeline::outputLoop() {
    applyThreadSettings("st-output", options_.outputCpu);
    PoseBatch batch;
    for (;;) {
        const uint32_t seen = outputWake_.load(std::memory_order_acquire);
        tickSinks(monotonicNs());
        if (!toOutput_.pop(batch)) {
            if (stopRequested_.load(std::memory_order_relaxed)) break;
            if (processingDone_.load(std::memory_order_acquire) && toOutput_.size() == 0)
                finished_.store(true, std::memory_order_release);
            sleepUntilWoken(outputWake_, seen, kTickNs);
            continue;
        }
        bool ok = true;
        for (size_t i = 0; i < sinks_.size(); ++i) {
            if (sinks_[i]->write(batch) < 0) {
                sinkErrors_[i].fetch_add(1, std::memory_order_relaxed);
                ok = false;
            } else {
                sinkWritten_[i].fetch_add(1, std::memory_order_relaxed);
            }
        }
        const int64_t now = monotonicNs();
        latency_.record(now - batch.handoverNs);
        lastOutputNs_.store(now, std::memory_order_relaxed);
        batchesOut_.fetch_add(1, std::memory_order_relaxed);
        if (!ok) outputErrors_.fetch_add(1, std::memory_order_relaxed);
    }
}

PipelineStats Pipeline::stats() const {
    PipelineStats s;
    for (int i = 0; i < 2; ++i) {
        const Camera& c = *cameras_[i];
        s.cameras[i].name = std::string(c.source->name());
        s.cameras[i].source = c.source->counters();
        s.cameras[i].queueDrops = c.toProcessing.drops();
        s.cameras[i].running = c.running.load(std::memory_order_relaxed);
        s.cameras[i].deviceLost = c.deviceLost.load(std::memory_order_relaxed);
    }
    s.pairs = pairs_.load(std::memory_order_relaxed);
    s.unpaired = unpaired_.load(std::memory_order_relaxed);
    s.pairsSkipped = pairsSkipped_.load(std::memory_order_relaxed) + pairsDropped_.load(std::memory_order_relaxed);
    s.outputQueueDrops = toOutput_.drops();
    s.batchesOut = batchesOut_.load(std::memory_order_relaxed);
    s.outputErrors = outputErrors_.load(std::memory_order_relaxed);
    for (size_t i = 0; i < sinks_.size(); ++i)
        s.sinks.push_back({std::string(sinks_[i]->name()), sinkWritten_[i].load(std::memory_order_relaxed),
                           sinkErrors_[i].load(std::memory_order_relaxed), sinks_[i]->dropped()});
    s.lastOutputNs = lastOutputNs_.load(std::memory_order_relaxed);
    s.latencyP50Ns = latency_.quantileNs(0.5);
    s.latencyP99Ns = latency_.quantileNs(0.99);
    s.latencyMaxNs = latency_.maxNs();
    s.latencySamples = latency_.count();
    s.residentKib = residentKib();
    s.finished = finished_.load(std::memory_order_acquire);
    s.processP50Ns = processTime_.quantileNs(0.5);
    s.processP99Ns = processTime_.quantileNs(0.99);
    return s;
}

int64_t residentKib() {
    // /proc/self/statm: size resident shared ... in pages; read with plain syscalls so a
    // status dump allocates nothing beyond its string
    const int fd = open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
    if (fd < 0) return -1;
    char buf[128];
    const ssize_t n = read(fd, buf, sizeof buf - 1);
    close(fd);
    if (n <= 0) return -1;
    buf[n] = 0;
    long long size = 0, resident = 0;
    if (sscanf(buf, "%lld %lld", &size, &resident) != 2) return -1;
    return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

namespace {
uint64_t framesDropped(const PipelineStats& s) {
    uint64_t d = s.outputQueueDrops;
    for (const auto& c : s.cameras) d += c.queueDrops + c.source.dropped;
    return d;
}
}  // namespace

std::string statusLine(const PipelineStats& now, const PipelineStats& before, double seconds) {
    const double fps = seconds > 0 ? double(now.batchesOut - before.batchesOut) / seconds : 0;
    char text[256];
    if (now.batchesOut == before.batchesOut) {
        snprintf(text, sizeof text, "no frames (%s%s); pairs %llu, drops %llu",
                 now.cameras[0].deviceLost || now.cameras[1].deviceLost ? "camera lost" : "waiting",
                 now.finished ? ", end of stream" : "",
                 (unsigned long long)now.pairs, (unsigned long long)framesDropped(now));
    } else {
        snprintf(text, sizeof text, "%.1f fps; latency p50 %.2f ms p99 %.2f ms; drops %llu; unpaired %llu",
                 fps, double(now.latencyP50Ns) / 1e6, double(now.latencyP99Ns) / 1e6,
                 (unsigned long long)framesDropped(now), (unsigned long long)now.unpaired);
    }
    return text;
}

std::string statusJson(const PipelineStats& s, double fps) {
    std::string out;
    char buf[512];
    snprintf(buf, sizeof buf, "{\"fps\":%.2f,\"pairs\":%llu,\"unpaired\":%llu,\"batches_out\":%llu,"
             "\"pairs_skipped\":%llu,\"output_queue_drops\":%llu,\"output_errors\":%llu,"
             "\"latency_us\":{\"p50\":%.1f,\"p99\":%.1f,\"max\":%.1f,\"samples\":%llu},"
             "\"process_us\":{\"p50\":%.1f,\"p99\":%.1f},\"rss_kib\":%lld,\"cameras\":[",
             fps, (unsigned long long)s.pairs, (unsigned long long)s.unpaired,
             (unsigned long long)s.batchesOut, (unsigned long long)s.pairsSkipped, (unsigned long long)s.outputQueueDrops,
             (unsigned long long)s.outputErrors, double(s.latencyP50Ns) / 1e3,
             double(s.latencyP99Ns) / 1e3, double(s.latencyMaxNs) / 1e3,
             (unsigned long long)s.latencySamples, double(s.processP50Ns) / 1e3, double(s.processP99Ns) / 1e3, (long long)s.residentKib);
    out += buf;
    for (int i = 0; i < 2; ++i) {
        const CameraStats& c = s.cameras[i];
        snprintf(buf, sizeof buf, "%s{\"name\":\"%s\",\"delivered\":%llu,\"dropped\":%llu,\"errors\":%llu,"
                 "\"reconnects\":%llu,\"queue_drops\":%llu,\"streaming\":%s,\"device_lost\":%s}",
                 i ? "," : "", c.name.c_str(), (unsigned long long)c.source.delivered,
                 (unsigned long long)c.source.dropped, (unsigned long long)c.source.errors,
                 (unsigned long long)c.source.reconnects, (unsigned long long)c.queueDrops,
                 c.running ? "true" : "false", c.deviceLost ? "true" : "false");
        out += buf;
    }
    out += "],\"sinks\":[";
    for (size_t i = 0; i < s.sinks.size(); ++i) {
        snprintf(buf, sizeof buf, "%s{\"name\":\"%s\",\"written\":%llu,\"errors\":%llu,\"dropped\":%llu}",
                 i ? "," : "", s.sinks[i].name.c_str(), (unsigned long long)s.sinks[i].written,
                 (unsigned long long)s.sinks[i].errors, (unsigned long long)s.sinks[i].dropped);
        out += buf;
    }
    out += "]}";
    return out;
}

}  // namespace st
