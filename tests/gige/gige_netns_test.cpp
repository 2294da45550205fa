// Two real GigE Vision devices (Aravis's fake GV camera, GVCP/GVSP over UDP) in network
// namespaces the test creates: open by address, name and serial; acquire and pair frames
// from both while the cameras drop packets; recover when one camera is killed and
// restarted. Needs root (exit 77 otherwise); see fake_gige_rig.h for the isolation.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <thread>

#include "capture/aravis_source.h"
#include "capture/paired_stereo_source.h"
#include "core/clock.h"
#include "fake_gige_rig.h"

namespace st {
namespace {

using testing::FakeGigeRig;
using Clock = std::chrono::steady_clock;

bool isFakeRamp(const ImageView& img) {
    const int origin = img.row(0)[0];
    for (int y = 0; y < img.height; y += 7)
        for (int x = 0; x < img.width; x += 5)
            if (img.row(y)[x] != (origin + x + y) % 255) return false;
    return true;
}

AravisConfig gigeConfig(const std::string& camera) {
    AravisConfig c;
    c.camera = camera;
    c.packetSize = 8000;  // jumbo frames on the 9000-byte veth
    c.socketBufferBytes = 4 << 20;
    c.silenceProbeMs = 500;
    c.reconnectMinMs = 100;
    c.reconnectMaxMs = 1000;
    return c;
}

// Triggers a camera every `period` from `epoch` on, until stopped. One thread per
// camera on a common schedule, so that both cameras get each trigger within
// microseconds, and a camera that is gone blocks only its own thread (a GVCP write to
// it times out). The fake GV camera looks at its trigger register on a 25 Hz grid of
// the wall clock (the same grid for both fakes): triggering at 25 Hz half-way between
// grid instants gives each trigger exactly one frame, on the same instant for both,
// unless a trigger thread is held up by 20 ms.
class Trigger {
public:
    Trigger(AravisSource& source, std::chrono::microseconds period, Clock::time_point epoch)
        : thread_([this, &source, period, epoch] {
              auto next = epoch;
              while (!stop_) {
                  std::this_thread::sleep_until(next);
                  next += period;
                  (void)source.softwareTrigger();  // -ENODEV while the camera is gone
              }
          }) {}
    ~Trigger() {
        stop_ = true;
        thread_.join();
    }

private:
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

TEST(GigeFake, OpensByAddressNameSerialAndThroughALocalAddress) {
    FakeGigeRig rig;
    const std::string address = rig.addCamera(1, "STA", 0);
    struct Way {
        const char* what;
        AravisConfig config;
    };
    std::vector<Way> ways = {{"address", gigeConfig(address)},
                             {"vendor-serial name", gigeConfig("Aravis-STA")},
                             {"device id", gigeConfig("Aravis-Fake-STA")},
                             {"serial", gigeConfig("serial:STA")},
                             {"local address", gigeConfig(address)}};
    ways.back().config.localAddress = rig.localAddress(1);
    ways[1].config.format = PixelFormat::kRgb24;  // 768 KiB frames: ~100 jumbo packets
    for (Way& way : ways) {
        way.config.frameRate = 100;
        AravisSource src(way.config);
        ASSERT_EQ(src.start(), 0) << way.what << ": " << src.error();
        Frame f;
        ASSERT_EQ(src.next(f, 3000), 0) << way.what << ": " << src.error();
        EXPECT_EQ(f.image.width, 512) << way.what;
        if (f.image.format == PixelFormat::kGrey) {
            EXPECT_TRUE(isFakeRamp(f.image)) << way.what;
        } else {
            EXPECT_EQ(f.image.format, PixelFormat::kRgb24) << way.what;
        }
        src.release(f);
        src.stop();
    }
    AravisSource nobody(gigeConfig("10.77.1.99"));
    EXPECT_EQ(nobody.start(), -ENODEV);
    EXPECT_NE(nobody.error().find("10.77.1.99"), std::string::npos) << nobody.error();
}

TEST(GigeFake, StereoPairsUnderPacketLossAndSurvivesACameraRestart) {
    constexpr int kLostPerThousand = 5;
    constexpr int kFrames = 100;
    FakeGigeRig rig;
    const std::string leftAddress = rig.addCamera(1, "LEFT", kLostPerThousand);
    rig.addCamera(2, "RIGHT", kLostPerThousand);

    AravisConfig lc = gigeConfig(leftAddress);   // by address
    AravisConfig rc = gigeConfig("serial:RIGHT");  // by serial, through discovery
    for (AravisConfig* c : {&lc, &rc}) {
        c->trigger = AravisTrigger::kSoftware;
        c->frameRate = 500;  // the fake answers a trigger within one frame period
    }
    auto leftOwned = std::make_unique<AravisSource>(lc);
    auto rightOwned = std::make_unique<AravisSource>(rc);
    AravisSource& left = *leftOwned;
    AravisSource& right = *rightOwned;
    PairedStereoOptions options;
    // Frames 40 ms apart. Host timestamps (first packet seen by Aravis's thread) jitter
    // by up to ~15 ms on a loaded 2-core machine: let count matches be up to half a
    // period apart; a wrong counter offset still shows as 40 ms.
    options.pairing.toleranceNs = 15'000'000;
    options.pairing.triggerSkewLimitNs = 20'000'000;
    options.pairing.queueDepth = 4;
    PairedStereoSource stereo(std::move(leftOwned), std::move(rightOwned), options);
    ASSERT_EQ(stereo.start(), 0) << left.error() << " / " << right.error();

    // Takes pairs until `wanted` pairs came, or (wanted < 0) until both cameras
    // delivered -wanted frames; returns the pairs taken.
    // The fake paints its frame id into every pixel: (pixel (0,0) - sequence) mod 255
    // stays constant if our sequence numbers are the camera's own frame count.
    std::array<int, 2> idMinusSequence{-1, -1};
    auto checkSequence = [&](int side, const Frame& f) {
        const int d = int((f.image.row(0)[0] + 255 * 1000 - f.sequence % 255) % 255);
        if (idMinusSequence[side] < 0) idMinusSequence[side] = d;
        EXPECT_EQ(d, idMinusSequence[side]) << (side ? "right" : "left") << " sequence "
                                            << f.sequence << " is not the camera's frame id";
    };
    bool sameConnection = true;
    auto takePairs = [&](int wanted, int seconds, std::set<const uint8_t*>* buffers) {
        int got = 0;
        StereoPair p;
        const auto until = Clock::now() + std::chrono::seconds(seconds);
        auto done = [&] {
            if (wanted >= 0) return got >= wanted;
            const StereoCounters c = stereo.counters();
            return c.left.delivered >= uint64_t(-wanted) && c.right.delivered >= uint64_t(-wanted);
        };
        while (!done() && Clock::now() < until) {
            if (stereo.next(p, 200) != 0) continue;
            EXPECT_EQ(p.left.image.format, PixelFormat::kGrey);
            EXPECT_TRUE(isFakeRamp(p.left.image));
            EXPECT_TRUE(isFakeRamp(p.right.image));
            EXPECT_LE(std::llabs(p.skewNs), options.pairing.triggerSkewLimitNs);

            if (sameConnection) {
                checkSequence(0, p.left);
                checkSequence(1, p.right);
            }
            if (buffers) {
                buffers->insert(p.left.image.data);
                buffers->insert(p.right.image.data);
            }
            stereo.release(p);
            ++got;
        }
        return got;
    };

    {
        // Half-way between two instants of the fakes' grid (multiples of 40 ms of
        // CLOCK_REALTIME), expressed on the steady clock.
        const auto period = std::chrono::microseconds(40'000);
        const auto realNow = std::chrono::system_clock::now().time_since_epoch();
        const auto intoGrid = std::chrono::duration_cast<std::chrono::microseconds>(realNow) % period;
        auto wait = period / 2 - intoGrid;
        if (wait < std::chrono::microseconds(5'000)) wait += period;
        const auto epoch = Clock::now() + wait;
        Trigger tl(left, period, epoch), tr(right, period, epoch);
        std::set<const uint8_t*> buffers;
        const int64_t t0 = monotonicNs();
        const int pairs = takePairs(-kFrames, 30, &buffers);
        const double seconds = double(monotonicNs() - t0) * 1e-9;
        const StereoCounters c = stereo.counters();
        ASSERT_GE(c.left.delivered, uint64_t(kFrames));
        ASSERT_GE(c.right.delivered, uint64_t(kFrames));
        // A pair needs both frames whole: about (1 - 0.16)^2 = 70 % of the triggers;
        // host-side stamping under load costs some more (pairs refused for skew).
        EXPECT_GE(pairs, kFrames / 2);
        // The first pair (by timestamp) teaches the counter offset; a trigger that
        // straddles the fakes' 40 ms grid makes one camera skip a beat, and the pairer
        // learns the offset again.
        EXPECT_GE(c.pairing.pairsByTrigger + c.pairing.triggerOffsetLearned, c.pairing.pairs);
        EXPECT_LE(c.pairing.triggerOffsetLearned, 10u);
        // Zero copy: pixels live in the 2 x 8 stream buffers, recycled.
        EXPECT_LE(buffers.size(), 16u);

        // Packet statistics against the loss the fake was told to cause. This fake
        // never answers resend requests, so a frame is whole only if none of its n
        // packets was dropped: expect a fraction 1 - (1 - ratio)^n of frames lost.
        // (Aravis's own missing-packet counter counts what a given-up frame still
        // lacked when it was closed, which runs several times the dropped packets.)
        for (AravisSource* s : {&left, &right}) {
            const AravisTransportStats t = s->transportStats();
            const SourceCounters sc = s->counters();
            const double frames = double(t.completedBuffers + t.failedBuffers);
            const double packetsPerFrame = double(t.receivedPackets) / frames;
            const double ratio = kLostPerThousand / 1000.0;
            const double expectedFailed = 1 - std::pow(1 - ratio, packetsPerFrame);
            const double failed = double(t.failedBuffers) / frames;
            const double estimatedRatio = 1 - std::pow(1 - failed, 1 / packetsPerFrame);
            std::printf("[gige] %s: %llu frames whole, %llu incomplete (%.1f %%, %.1f %% expected "
                        "for %.1f packets/frame at the fake's %.2f %% loss: estimated loss "
                        "%.2f %%); Aravis: %llu packets received, %llu missing, %llu resend "
                        "requests, %llu resent, %llu underruns; %llu frames never seen\n",
                        std::string(s->name()).c_str(), (unsigned long long)t.completedBuffers,
                        (unsigned long long)t.failedBuffers, 100 * failed, 100 * expectedFailed,
                        packetsPerFrame, 100 * ratio, 100 * estimatedRatio,
                        (unsigned long long)t.receivedPackets, (unsigned long long)t.missingPackets,
                        (unsigned long long)t.resendRequests, (unsigned long long)t.resentPackets,
                        (unsigned long long)t.underruns, (unsigned long long)sc.dropped);
            EXPECT_GT(packetsPerFrame, 30);  // 512 x 512 Mono8 in 8000-byte packets
            EXPECT_LT(packetsPerFrame, 40);
            EXPECT_GT(failed, expectedFailed / 3);
            EXPECT_LT(failed, expectedFailed * 3);
            EXPECT_GT(t.missingPackets, 0u);
            EXPECT_GT(t.resendRequests, 0u);  // Aravis asks; this fake never resends
            EXPECT_EQ(t.resentPackets, 0u);
            // Aravis counts a frame when it closes it, we when we take it: the few in
            // between are the stream's output queue.
            EXPECT_LE(sc.errors, t.failedBuffers);
            EXPECT_LE(t.failedBuffers, sc.errors + 8);
            EXPECT_LE(sc.delivered, t.completedBuffers);
            EXPECT_LE(t.completedBuffers, sc.delivered + 8);
        }
        std::printf("[gige] %d pairs in %.2f s; skew mean %.0f us, |skew| p99 <= %lld us, "
                    "unpaired left %llu right %llu\n",
                    pairs, seconds, c.skew.meanNs() / 1e3, (long long)c.skew.absPercentileNs(0.99) / 1000,
                    (unsigned long long)c.pairing.unpaired[0], (unsigned long long)c.pairing.unpaired[1]);

        // The right camera dies. The left keeps streaming; pairs stop; the right source
        // reports the camera gone and keeps trying to reopen it.
        std::printf("[gige] pairing: %llu by trigger count, offset learned %llu times, "
                    "%llu count matches refused for skew\n",
                    (unsigned long long)c.pairing.pairsByTrigger,
                    (unsigned long long)c.pairing.triggerOffsetLearned,
                    (unsigned long long)c.pairing.triggerSkewRejects);
        sameConnection = false;
        rig.killCamera(2);
        const auto killedAt = Clock::now();
        bool reported = false;
        while (!reported && Clock::now() - killedAt < std::chrono::seconds(15)) {
            StereoPair p;
            if (stereo.next(p, 100) == 0) stereo.release(p);
            reported = stereo.counters().lastResult[1] == -ENODEV;
        }
        ASSERT_TRUE(reported) << "right camera loss not detected";
        const double detectS = std::chrono::duration<double>(Clock::now() - killedAt).count();
        const uint64_t leftBefore = stereo.counters().left.delivered;
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        EXPECT_GT(stereo.counters().left.delivered, leftBefore) << "left stalled with the right";

        rig.restartCamera(2);
        const auto restartedAt = Clock::now();
        ASSERT_EQ(takePairs(20, 20, nullptr), 20) << "no pairs after the restart: " << right.error();
        const double recoverS = std::chrono::duration<double>(Clock::now() - restartedAt).count();
        const StereoCounters after = stereo.counters();
        EXPECT_EQ(after.right.reconnects, 1u);
        EXPECT_EQ(after.left.reconnects, 0u);
        EXPECT_GE(after.pairing.triggerOffsetLearned, 2u);  // relearned after the restart
        std::printf("[gige] right camera killed: loss reported after %.2f s; restarted: 20 pairs "
                    "again within %.2f s (reconnects %llu)\n",
                    detectS, recoverS, (unsigned long long)after.right.reconnects);
    }
    stereo.stop();
}

}  // namespace
}  // namespace st

int main(int argc, char** argv) {
    // Before gtest or Aravis start any thread: the namespace is per thread.
    std::string why;
    if (!st::testing::FakeGigeRig::enterPrivateNetwork(why)) {
        std::printf("gige_netns_test skipped: %s\n", why.c_str());
        return 77;
    }
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
