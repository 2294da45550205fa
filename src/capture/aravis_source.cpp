#include "capture/aravis_source.h"

#include <arpa/inet.h>
#include <arv.h>

#include <cerrno>
#include <chrono>
#include <ctime>

#include "core/clock.h"

namespace st {
namespace {

constexpr int64_t kMs = 1'000'000;

struct PfncEntry {
    uint32_t pfnc;
    PixelFormat format;
};
constexpr PfncEntry kPfnc[] = {
    {ARV_PIXEL_FORMAT_MONO_8, PixelFormat::kGrey},
    {ARV_PIXEL_FORMAT_BAYER_RG_8, PixelFormat::kBayerRggb},
    {ARV_PIXEL_FORMAT_BAYER_BG_8, PixelFormat::kBayerBggr},
    {ARV_PIXEL_FORMAT_BAYER_GR_8, PixelFormat::kBayerGrbg},
    {ARV_PIXEL_FORMAT_BAYER_GB_8, PixelFormat::kBayerGbrg},
    {ARV_PIXEL_FORMAT_RGB_8_PACKED, PixelFormat::kRgb24},
    {ARV_PIXEL_FORMAT_BGR_8_PACKED, PixelFormat::kBgr24},
    {ARV_PIXEL_FORMAT_YUV_422_YUYV_PACKED, PixelFormat::kYuyv},
    {ARV_PIXEL_FORMAT_YUV_422_PACKED, PixelFormat::kUyvy},
};

std::string takeMessage(GError*& e) {
    std::string m = e ? e->message : "unknown error";
    g_clear_error(&e);
    return m;
}

bool isIpv4(const std::string& s) {
    in_addr a{};
    return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

// Host time of the frame in CLOCK_MONOTONIC: Aravis stamps buffers with the real-time
// clock when their first packet arrives.
int64_t monotonicFromRealtime(uint64_t realtimeNs) {
    timespec rt{}, mt{};
    clock_gettime(CLOCK_REALTIME, &rt);
    clock_gettime(CLOCK_MONOTONIC, &mt);
    const int64_t offset = (int64_t(rt.tv_sec) - int64_t(mt.tv_sec)) * 1'000'000'000 +
                           (int64_t(rt.tv_nsec) - int64_t(mt.tv_nsec));
    return int64_t(realtimeNs) - offset;
}

}  // namespace

std::optional<PixelFormat> fromPfnc(uint32_t pfnc) {
    for (const PfncEntry& e : kPfnc)
        if (e.pfnc == pfnc) return e.format;
    return std::nullopt;
}

uint32_t toPfnc(PixelFormat format) {
    for (const PfncEntry& e : kPfnc)
        if (e.format == format) return e.pfnc;
    return 0;
}

struct AravisSource::Generation {
    ArvCamera* camera = nullptr;
    ArvStream* stream = nullptr;
    gulong lostHandler = 0;
    std::atomic<bool> lost{false};
    uint32_t id = 0;
    bool gv = false;
    guint receivedInfo = G_MAXUINT;  // stream info ids, looked up once
    guint resendInfo = G_MAXUINT;
    // Frame id unwrapping (GVSP 1.x block ids are 16 bits).
    bool haveId = false;
    bool wideIds = false;
    bool zeroIdSeen = false;
    uint64_t lastRawId = 0;  // of the newest frame
    uint64_t newest = 0;     // its position since this connection
    uint64_t seen = 0;       // buffers of any status handed over by Aravis
    // Camera clock to host monotonic (see mapCameraTime).
    bool haveOffset = false;
    int64_t offsetNs = 0;
    int64_t lastArrivalNs = 0;

    ~Generation() {
        if (camera) {
            ArvDevice* device = arv_camera_get_device(camera);
            if (lostHandler) g_signal_handler_disconnect(device, lostHandler);
            if (!lost) {
                GError* e = nullptr;
                arv_camera_stop_acquisition(camera, &e);
                g_clear_error(&e);
            }
        }
        if (stream) g_object_unref(stream);
        if (camera) g_object_unref(camera);
    }
};

AravisSource::AravisSource(const AravisConfig& config) : config_(config) {
    name_ = "aravis:" + config_.camera;
    if (config_.buffers < 2) config_.buffers = 2;
    if (config_.buffers > kMaxOut) config_.buffers = kMaxOut;
}

AravisSource::~AravisSource() { stop(); }

void AravisSource::setError(std::string text) {
    std::lock_guard lock(statsMutex_);
    error_ = std::move(text);
}

std::string AravisSource::error() const {
    std::lock_guard lock(statsMutex_);
    return error_;
}

int AravisSource::open(std::unique_ptr<Generation>& out, std::string& error) {
    GError* e = nullptr;
    ArvCamera* camera = nullptr;
    const std::string& who = config_.camera;
    if (who.rfind("Fake_", 0) == 0) arv_enable_interface("Fake");

    if (!config_.localAddress.empty()) {
        if (!isIpv4(who) || !isIpv4(config_.localAddress)) {
            error = "aravis local_address: needs camera and local_address as IPv4 addresses, got '" +
                    who + "' and '" + config_.localAddress + "'";
            return -EINVAL;
        }
        GInetAddress* local = g_inet_address_new_from_string(config_.localAddress.c_str());
        GInetAddress* remote = g_inet_address_new_from_string(who.c_str());
        ArvDevice* device = arv_gv_device_new(local, remote, &e);
        g_object_unref(local);
        g_object_unref(remote);
        if (device) {
            camera = arv_camera_new_with_device(device, &e);
            g_object_unref(device);  // the camera holds its own reference
        }
    } else if (who.rfind("serial:", 0) == 0) {
        const std::string serial = who.substr(7);
        arv_update_device_list();
        for (unsigned i = 0; i < arv_get_n_devices() && !camera; ++i) {
            const char* s = arv_get_device_serial_nbr(i);
            if (s && serial == s) camera = arv_camera_new(arv_get_device_id(i), &e);
        }
        if (!camera && !e) {
            error = "aravis camera: no camera with serial number '" + serial + "' answered discovery";
            return -ENODEV;
        }
    } else {
        camera = arv_camera_new(who.c_str(), &e);
    }
    if (!camera) {
        error = "aravis camera '" + who + "': " + takeMessage(e);
        return -ENODEV;
    }

    auto g = std::make_unique<Generation>();
    g->camera = camera;
    g->id = ++generationCounter_;
    g->gv = arv_camera_is_gv_device(camera);
    auto fail = [&](const std::string& what) {
        error = "aravis " + what + " (camera '" + who + "'): " + takeMessage(e);
        return -EINVAL;
    };

    if (config_.format) {
        const uint32_t pfnc = toPfnc(*config_.format);
        if (pfnc == 0) {
            error = "aravis format: " + std::string(st::name(*config_.format)) +
                    " has no GenICam equivalent";
            return -EINVAL;
        }
        arv_camera_set_pixel_format(camera, pfnc, &e);
        if (e || arv_camera_get_pixel_format(camera, nullptr) != pfnc) {
            g_clear_error(&e);
            std::string offered;
            guint n = 0;
            const char** names = arv_camera_dup_available_pixel_formats_as_strings(camera, &n, nullptr);
            for (guint i = 0; i < n; ++i) offered += (i ? ", " : "") + std::string(names[i]);
            g_free(names);
            error = "aravis format: camera '" + who + "' does not deliver " +
                    std::string(st::name(*config_.format)) + "; it offers " + offered;
            return -EINVAL;
        }
    }
    if (config_.width > 0 || config_.height > 0) {
        gint x, y, w, h;
        arv_camera_get_region(camera, &x, &y, &w, &h, &e);
        if (e) return fail("region");
        arv_camera_set_region(camera, 0, 0, config_.width > 0 ? config_.width : w,
                              config_.height > 0 ? config_.height : h, &e);
        if (e) return fail("width/height");
    }
    // The rate first: Aravis's arv_camera_set_frame_rate switches FrameStart triggering
    // off. For a triggered camera it bounds how fast triggers are answered.
    if (config_.frameRate > 0) {
        arv_camera_set_frame_rate(camera, config_.frameRate, &e);
        if (e) return fail("frame_rate");
    }
    switch (config_.trigger) {
        case AravisTrigger::kFreeRun:
            arv_camera_clear_triggers(camera, &e);
            if (e) return fail("trigger off");
            break;
        case AravisTrigger::kSoftware:
            arv_camera_set_trigger(camera, "Software", &e);
            if (e) return fail("trigger software");
            break;
        case AravisTrigger::kHardware:
            arv_camera_set_trigger(camera, config_.triggerSource.c_str(), &e);
            if (e) return fail("trigger_source " + config_.triggerSource);
            break;
    }
    if (config_.exposureUs > 0) {
        arv_camera_set_exposure_time(camera, config_.exposureUs, &e);
        if (e) return fail("exposure_us");
    }
    if (config_.gainDb >= 0) {
        arv_camera_set_gain(camera, config_.gainDb, &e);
        if (e) return fail("gain_db");
    }
    if (g->gv && config_.packetSize > 0) {
        arv_camera_gv_set_packet_size(camera, config_.packetSize, &e);
        if (e) return fail("packet_size " + std::to_string(config_.packetSize));
    }

    g->stream = arv_camera_create_stream(camera, nullptr, nullptr, &e);
    if (!g->stream) return fail("stream");
    if (g->gv) {
        if (config_.socketBufferBytes > 0)
            g_object_set(g->stream, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_FIXED,
                         "socket-buffer-size", config_.socketBufferBytes, nullptr);
        g_object_set(g->stream, "packet-resend",
                     config_.packetResend ? ARV_GV_STREAM_PACKET_RESEND_ALWAYS
                                          : ARV_GV_STREAM_PACKET_RESEND_NEVER,
                     nullptr);
    }
    for (guint i = 0; i < arv_stream_get_n_infos(g->stream); ++i) {
        const std::string info = arv_stream_get_info_name(g->stream, i);
        if (info == "n_received_packets") g->receivedInfo = i;
        if (info == "n_resend_requests") g->resendInfo = i;
    }
    const guint payload = arv_camera_get_payload(camera, &e);
    if (e || payload == 0) return fail("payload size");
    // All stream memory is allocated here, once per (re)connection.
    for (int i = 0; i < config_.buffers; ++i)
        arv_stream_push_buffer(g->stream, arv_buffer_new_allocate(payload));

    g->lostHandler = g_signal_connect_swapped(
        arv_camera_get_device(camera), "control-lost",
        G_CALLBACK(+[](Generation* gen) { gen->lost = true; }), g.get());
    arv_camera_start_acquisition(camera, &e);
    if (e) return fail("acquisition start");
    out = std::move(g);
    return 0;
}

int AravisSource::start() {
    if (started_) return 0;
    std::unique_ptr<Generation> g;
    std::string why;
    const int rc = open(g, why);
    if (rc < 0) {
        setError(why);
        return rc;
    }
    freeSlot_ = -1;
    for (int i = kMaxOut - 1; i >= 0; --i) out_[i] = OutSlot{nullptr, 0, freeSlot_}, freeSlot_ = i;
    {
        std::lock_guard lock(statsMutex_);
        counters_ = SourceCounters{};
        closedStats_ = stats_ = AravisTransportStats{};
        error_.clear();
    }
    sequenceBase_ = 0;
    droppedClosed_ = 0;
    current_ = std::move(g);
    connected_ = true;
    lastActivityNs_ = lastProbeNs_ = monotonicNs();
    quit_ = false;
    reconnectWanted_ = false;
    worker_ = std::thread([this] { worker(); });
    started_ = true;
    return 0;
}

void AravisSource::stop() {
    if (!started_) return;
    {
        std::lock_guard lock(genMutex_);
        quit_ = true;
    }
    workerWake_.notify_all();
    worker_.join();
    for (OutSlot& s : out_) {
        if (s.buffer) g_object_unref(static_cast<ArvBuffer*>(s.buffer));
        s.buffer = nullptr;
    }
    std::lock_guard lock(genMutex_);
    current_.reset();
    pending_.reset();
    retired_.clear();
    probeTarget_ = nullptr;
    connected_ = false;
    started_ = false;
}

// The worker closes lost cameras, probes silent ones and reopens, so that next() never
// blocks on the network beyond its timeout (GVCP timeouts run to seconds).
void AravisSource::worker() {
    int backoffMs = config_.reconnectMinMs;
    auto nextAttempt = std::chrono::steady_clock::now();
    std::unique_lock lock(genMutex_);
    while (!quit_) {
        workerWake_.wait_until(lock, reconnectWanted_ ? nextAttempt
                                                      : std::chrono::steady_clock::now() +
                                                            std::chrono::seconds(1),
                               [&] {
                                   return quit_ || !retired_.empty() || probeTarget_ ||
                                          (reconnectWanted_ &&
                                           std::chrono::steady_clock::now() >= nextAttempt);
                               });
        if (quit_) break;
        if (!retired_.empty()) {
            auto dying = std::move(retired_);
            retired_.clear();
            lock.unlock();
            for (auto& g : dying) accumulate(*g);
            dying.clear();  // stop acquisition (if still reachable) and close
            lock.lock();
            continue;
        }
        if (Generation* target = probeTarget_) {
            probeTarget_ = nullptr;
            lock.unlock();
            guint32 value = 0;
            GError* e = nullptr;
            if (!arv_device_read_register(arv_camera_get_device(target->camera), 0, &value, &e)) {
                target->lost = true;
                setError("aravis camera '" + config_.camera + "' stopped answering: " +
                         takeMessage(e));
            }
            g_clear_error(&e);
            lock.lock();
            continue;
        }
        if (reconnectWanted_ && std::chrono::steady_clock::now() >= nextAttempt && !pending_) {
            lock.unlock();
            std::unique_ptr<Generation> g;
            std::string why;
            const int rc = open(g, why);
            lock.lock();
            if (rc == 0) {
                pending_ = std::move(g);
                reconnectWanted_ = false;
                backoffMs = config_.reconnectMinMs;
            } else {
                setError(why);
                nextAttempt = std::chrono::steady_clock::now() + std::chrono::milliseconds(backoffMs);
                backoffMs = std::min(backoffMs * 2, config_.reconnectMaxMs);
            }
        }
    }
}

void AravisSource::adoptPending() {
    std::lock_guard lock(genMutex_);
    if (!pending_) return;
    current_ = std::move(pending_);
    connected_ = true;
    lastActivityNs_ = lastProbeNs_ = monotonicNs();
    std::lock_guard s(statsMutex_);
    ++counters_.reconnects;
}

void AravisSource::retireCurrent() {
    if (current_->haveId) {
        sequenceBase_ += current_->newest + 1;
        droppedClosed_ += neverSeen(*current_);
    }
    std::lock_guard lock(genMutex_);
    if (probeTarget_ == current_.get()) probeTarget_ = nullptr;
    retired_.push_back(std::move(current_));
    reconnectWanted_ = true;
    connected_ = false;
    workerWake_.notify_all();
}

AravisTransportStats AravisSource::liveStats(const Generation& g) const {
    AravisTransportStats s;
    guint64 completed = 0, failures = 0, underruns = 0;
    arv_stream_get_statistics(g.stream, &completed, &failures, &underruns);
    s.completedBuffers = completed;
    s.failedBuffers = failures;
    s.underruns = underruns;
    if (g.gv) {
        guint64 resent = 0, missing = 0;
        arv_gv_stream_get_statistics(ARV_GV_STREAM(g.stream), &resent, &missing);
        s.resentPackets = resent;
        s.missingPackets = missing;
        if (g.receivedInfo != G_MAXUINT)
            s.receivedPackets = arv_stream_get_info_uint64(g.stream, g.receivedInfo);
        if (g.resendInfo != G_MAXUINT)
            s.resendRequests = arv_stream_get_info_uint64(g.stream, g.resendInfo);
    }
    return s;
}

// Per popped buffer: the counters and a snapshot of the stream's statistics for other
// threads (reading them is a few field loads; Aravis's stream thread writes them).
void AravisSource::updateStats(bool failed) {
    const AravisTransportStats live = liveStats(*current_);
    std::lock_guard s(statsMutex_);
    if (failed)
        ++counters_.errors;
    else
        ++counters_.delivered;
    stats_ = closedStats_;
    stats_.completedBuffers += live.completedBuffers;
    stats_.failedBuffers += live.failedBuffers;
    stats_.underruns += live.underruns;
    stats_.receivedPackets += live.receivedPackets;
    stats_.missingPackets += live.missingPackets;
    stats_.resendRequests += live.resendRequests;
    stats_.resentPackets += live.resentPackets;
}

void AravisSource::accumulate(const Generation& g) {
    if (!g.stream) return;
    const AravisTransportStats s = liveStats(g);
    std::lock_guard lock(statsMutex_);
    closedStats_.completedBuffers += s.completedBuffers;
    closedStats_.failedBuffers += s.failedBuffers;
    closedStats_.underruns += s.underruns;
    closedStats_.receivedPackets += s.receivedPackets;
    closedStats_.missingPackets += s.missingPackets;
    closedStats_.resendRequests += s.resendRequests;
    closedStats_.resentPackets += s.resentPackets;
    stats_ = closedStats_;
}

// Position of a frame in the camera's count since this connection. GVSP 1.x block ids
// are 16 bits and skip 0 on wrapping (extended ids are 64 bits). Aravis hands over an
// incomplete frame only when it gives up on it, often after newer frames: such a late
// frame gets its own, older position and moves nothing.
uint64_t AravisSource::unwrapFrameId(uint64_t raw) {
    Generation& g = *current_;
    ++g.seen;
    if (!g.haveId) {
        g.haveId = true;
        g.lastRawId = raw;
        g.newest = 0;
        return 0;
    }
    if (raw > 0xFFFF) g.wideIds = true;
    if (raw == 0) g.zeroIdSeen = true;
    int64_t delta;
    if (g.wideIds) {
        delta = int64_t(raw) - int64_t(g.lastRawId);
    } else {
        const int64_t forward = int64_t((raw - g.lastRawId) & 0xFFFF);
        if (forward < 0x8000) {
            delta = forward;
            if (raw < g.lastRawId && !g.zeroIdSeen && delta > 0) --delta;  // wrapped past 0
        } else {
            delta = forward - 0x10000;
            if (raw > g.lastRawId && !g.zeroIdSeen) ++delta;  // back across the wrap
        }
    }
    if (delta > 0) {
        g.newest += uint64_t(delta);
        g.lastRawId = raw;
        return g.newest;
    }
    return uint64_t(-delta) > g.newest ? 0 : g.newest - uint64_t(-delta);
}

// The camera's own timestamp (exposure, in its clock) on the host's CLOCK_MONOTONIC:
// plus the smallest (arrival - camera time) seen, which is the clock offset plus the
// shortest transfer. Host arrival times alone jitter with the scheduling of Aravis's
// receive thread (tens of ms on a loaded board); the camera's do not. The minimum is
// let rise by 100 ppm of elapsed time so that it follows a drifting camera clock.
int64_t AravisSource::mapCameraTime(Generation& g, uint64_t cameraNs, int64_t arrivalNs) const {
    if (config_.timestamps == AravisTimestamps::kHostArrival || cameraNs == 0) return arrivalNs;
    const int64_t sample = arrivalNs - int64_t(cameraNs);
    if (!g.haveOffset) {
        g.haveOffset = true;
        g.offsetNs = sample;
    } else {
        const int64_t elapsed = arrivalNs - g.lastArrivalNs;
        g.offsetNs = std::min(g.offsetNs + (elapsed > 0 ? elapsed / 10'000 : 0), sample);
    }
    g.lastArrivalNs = arrivalNs;
    return int64_t(cameraNs) + g.offsetNs;
}

// Frames the camera numbered that never arrived, whole or not (so far: a late frame
// may still turn up and lower it).
uint64_t AravisSource::neverSeen(const Generation& g) {
    return g.haveId && g.newest + 1 > g.seen ? g.newest + 1 - g.seen : 0;
}

int AravisSource::next(Frame& frame, int timeoutMs) {
    if (!started_) return -EINVAL;
    const int64_t deadline = monotonicNs() + int64_t(timeoutMs) * kMs;
    for (;;) {
        adoptPending();
        if (!current_) {
            // Reopening in the background; wait a little for it, bounded by the timeout.
            std::unique_lock lock(genMutex_);
            const int64_t left = deadline - monotonicNs();
            if (left > 0 && !pending_)
                workerWake_.wait_for(lock, std::chrono::nanoseconds(std::min<int64_t>(left, 50 * kMs)));
            if (pending_) continue;
            return -ENODEV;
        }
        if (current_->lost || triggerFailedGeneration_.load() == current_->id) {
            retireCurrent();
            return -ENODEV;
        }
        const int64_t now = monotonicNs();
        if (now - lastActivityNs_ > int64_t(config_.silenceProbeMs) * kMs &&
            now - lastProbeNs_ > int64_t(config_.silenceProbeMs) * kMs) {
            std::lock_guard lock(genMutex_);
            probeTarget_ = current_.get();
            lastProbeNs_ = now;
            workerWake_.notify_all();
        }
        const int64_t left = deadline - now;
        if (left <= 0) return -ETIMEDOUT;
        // Wake at least every 100 ms to notice a lost camera.
        const guint64 waitUs = guint64(std::min<int64_t>(left, 100 * kMs) / 1000);
        ArvBuffer* buffer = arv_stream_timeout_pop_buffer(current_->stream, waitUs);
        if (!buffer) continue;
        lastActivityNs_ = monotonicNs();

        const uint64_t sequence = sequenceBase_ + unwrapFrameId(arv_buffer_get_frame_id(buffer));
        {
            std::lock_guard s(statsMutex_);
            counters_.dropped = droppedClosed_ + neverSeen(*current_);
        }
        if (arv_buffer_get_status(buffer) != ARV_BUFFER_STATUS_SUCCESS ||
            arv_buffer_get_payload_type(buffer) != ARV_BUFFER_PAYLOAD_TYPE_IMAGE) {
            arv_stream_push_buffer(current_->stream, buffer);
            updateStats(true);
            continue;
        }
        const auto format = fromPfnc(arv_buffer_get_image_pixel_format(buffer));
        size_t size = 0;
        const void* data = arv_buffer_get_image_data(buffer, &size);
        const int width = arv_buffer_get_image_width(buffer);
        const int height = arv_buffer_get_image_height(buffer);
        int xPadding = 0, yPadding = 0;
        arv_buffer_get_image_padding(buffer, &xPadding, &yPadding);
        const int stride = format ? width * bytesPerPixel(*format) + xPadding : 0;
        if (!format || !data || width <= 0 || height <= 0 ||
            size < size_t(stride) * size_t(height - 1) + size_t(width * bytesPerPixel(*format))) {
            arv_stream_push_buffer(current_->stream, buffer);
            std::lock_guard s(statsMutex_);
            ++counters_.errors;
            continue;
        }
        if (freeSlot_ < 0) {
            arv_stream_push_buffer(current_->stream, buffer);
            return -ENOBUFS;
        }
        const int slot = freeSlot_;
        freeSlot_ = out_[slot].nextFree;
        out_[slot] = OutSlot{buffer, current_->id, -1};

        frame = Frame{};
        frame.image.data = static_cast<const uint8_t*>(data);
        frame.image.width = width;
        frame.image.height = height;
        frame.image.stride = stride;
        frame.image.format = *format;
        const guint64 sysTs = arv_buffer_get_system_timestamp(buffer);
        const int64_t arrival = sysTs ? monotonicFromRealtime(sysTs) : lastActivityNs_;
        frame.timestampNs = mapCameraTime(*current_, arv_buffer_get_timestamp(buffer), arrival);
        frame.sequence = sequence;
        frame.hasTriggerCount = config_.trigger != AravisTrigger::kFreeRun;
        frame.triggerCount = uint32_t(sequence);
        frame.bufferId = slot;
        frame.handoverNs = monotonicNs();

        updateStats(false);
        return 0;
    }
}

void AravisSource::release(const Frame& frame) {
    const int slot = frame.bufferId;
    if (slot < 0 || slot >= kMaxOut || !out_[slot].buffer) return;
    auto* buffer = static_cast<ArvBuffer*>(out_[slot].buffer);
    if (current_ && out_[slot].generation == current_->id)
        arv_stream_push_buffer(current_->stream, buffer);
    else
        g_object_unref(buffer);  // its stream is gone (camera reconnected meanwhile)
    out_[slot] = OutSlot{nullptr, 0, freeSlot_};
    freeSlot_ = slot;
}

SourceCounters AravisSource::counters() const {
    std::lock_guard lock(statsMutex_);
    return counters_;
}

AravisTransportStats AravisSource::transportStats() const {
    std::lock_guard lock(statsMutex_);
    return stats_;
}

int AravisSource::softwareTrigger() {
    if (config_.trigger != AravisTrigger::kSoftware) return -EINVAL;
    ArvCamera* camera = nullptr;
    uint32_t generation = 0;
    {
        std::lock_guard lock(genMutex_);
        if (!current_ || current_->lost) return -ENODEV;
        // Our own reference: the write to a camera that just vanished takes seconds to
        // time out, and must hold up neither next() nor the worker meanwhile.
        camera = ARV_CAMERA(g_object_ref(current_->camera));
        generation = current_->id;
    }
    GError* e = nullptr;
    arv_camera_software_trigger(camera, &e);
    g_object_unref(camera);
    if (e) {
        // GVCP retries are exhausted: the camera is as good as gone.
        setError("aravis camera '" + config_.camera + "' did not take a trigger: " + takeMessage(e));
        triggerFailedGeneration_ = generation;
        return -ENODEV;
    }
    return 0;
}

}  // namespace st
