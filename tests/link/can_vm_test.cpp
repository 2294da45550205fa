// SocketCAN transport on a real kernel's vcan (runs inside the VM harness, one boot):
// the recorded pose sequence reaches candump and the firmware decoder unchanged and
// within quantization, commands are dispatched, rate limiting holds, ENOBUFS (a token-
// bucket qdisc on vcan2) keeps frames and drops the oldest, bus-off error frames stop
// sending until recovery, and an interface going down is survived.

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/clock.h"
#include "core/protocol_receiver.h"
#include "dbc_reader.h"
#include "link/socketcan_transport.h"
#include "pose_sequence.h"

namespace st::link {
namespace {

using proto::CanFrame;

// An independent raw socket: the "other node" on the bus.
struct RawSocket {
    int fd = -1;
    explicit RawSocket(const char* iface, bool fd_ = false, bool errors = false) {
        fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);
        if (fd < 0) return;
        const int on = 1, big = 4 << 20;
        if (fd_) setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on);
        if (errors) {
            const can_err_mask_t all = CAN_ERR_MASK;
            setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &all, sizeof all);
        }
        setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &big, sizeof big);
        sockaddr_can a{};
        a.can_family = AF_CAN;
        a.can_ifindex = int(if_nametoindex(iface));
        bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    }
    ~RawSocket() {
        if (fd >= 0) close(fd);
    }
    bool read(CanFrame& out) const {
        canfd_frame f{};
        const ssize_t n = ::read(fd, &f, sizeof f);
        if (n <= 0) return false;
        out.id = f.can_id;
        out.len = f.len;
        out.fd = n == CANFD_MTU;
        std::memcpy(out.data, f.data, f.len);
        return true;
    }
    bool write(uint32_t id, const uint8_t* data, uint8_t len) const {
        can_frame f{};
        f.can_id = id;
        f.len = len;
        std::memcpy(f.data, data, len);
        return ::write(fd, &f, sizeof f) == ssize_t(sizeof f);
    }
};

int sh(const std::string& cmd) { return std::system(cmd.c_str()); }

// Polls `step` until `done` or the deadline: the VM runs under TCG on a shared machine,
// so waits are bounded by generous deadlines, never by fixed sleeps.
template <class Done, class Step>
bool waitFor(Done done, Step step, double seconds = 20) {
    const int64_t end = monotonicNs() + int64_t(seconds * 1e9);
    while (!done()) {
        if (monotonicNs() > end) return false;
        step();
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return true;
}

bool haveVcan() { return if_nametoindex("vcan0") != 0 && if_nametoindex("vcan1") != 0; }

#define REQUIRE_VCAN() \
    if (!haveVcan()) GTEST_SKIP() << "no vcan0/vcan1: run through the VM harness (ctest -L vm)"

// candump -L as a separate process: the receiver the box's code has nothing to do with.
struct Candump {
    pid_t pid = -1;
    std::string log = "/tmp/candump.log";
    Candump() {
        pid = fork();
        if (pid == 0) {
            const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            dup2(out, 1);
            execlp("candump", "candump", "-L", "vcan0", "vcan1", nullptr);
            _exit(127);
        }
    }
    std::string text() const {
        std::ifstream in(log);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }
    // Sends a marker frame until candump has logged it (it is then surely listening).
    bool sync(const RawSocket& s, uint32_t id) const {
        const uint8_t d[1] = {0xAA};
        char marker[16];
        std::snprintf(marker, sizeof marker, "%03X#AA", id);
        // Generous: under TCG on a loaded machine candump can take seconds to start.
        for (int i = 0; i < 1200; ++i) {
            s.write(id, d, 1);
            std::this_thread::sleep_for(std::chrono::milliseconds(25));
            if (text().find(marker) != std::string::npos) return true;
        }
        return false;
    }
    ~Candump() {
        if (pid > 0) {
            kill(pid, SIGINT);
            waitpid(pid, nullptr, 0);
        }
    }
};

// "(1700000000.123456) vcan0 103#0311..." or "... 110##1<data>" (FD, one flags digit).
bool parseCandumpLine(const std::string& line, std::string& iface, CanFrame& f) {
    std::istringstream in(line);
    std::string ts, frame;
    if (!(in >> ts >> iface >> frame)) return false;
    const size_t hash = frame.find('#');
    if (hash == std::string::npos) return false;
    f.id = uint32_t(std::stoul(frame.substr(0, hash), nullptr, 16));
    f.fd = frame.size() > hash + 1 && frame[hash + 1] == '#';
    std::string hex = frame.substr(hash + (f.fd ? 3 : 1));
    f.len = uint8_t(hex.size() / 2);
    for (size_t i = 0; i < f.len; ++i) f.data[i] = uint8_t(std::stoul(hex.substr(2 * i, 2), nullptr, 16));
    return true;
}

TEST(CanVm, RecordedPoseSequenceReachesCandumpAndTheFirmwareDecoder) {
    REQUIRE_VCAN();
    const auto recording = test::recordedSequence(60, 3);
    RawSocket rx0("vcan0"), rx1("vcan1", true), marker("vcan0");
    ASSERT_GE(rx0.fd, 0);
    Candump candump;
    ASSERT_TRUE(candump.sync(marker, 0x7FF)) << "candump did not start";
    for (CanFrame f{}; rx0.read(f);) {
    }

    constexpr uint32_t kRate = 3000, kBurst = 16;
    SocketCanTransport classic, fd;
    ASSERT_EQ(classic.open(CanConfig{"vcan0", false, {proto::kDefaultBaseId, 0}, 8192, kRate, kBurst}), 0);
    ASSERT_EQ(fd.open(CanConfig{"vcan1", true, {proto::kDefaultBaseId, 0}, 8192}), 0);

    std::vector<CanFrame> got0, got1;
    auto drain = [&] {
        for (CanFrame f{}; rx0.read(f);) got0.push_back(f);
        for (CanFrame f{}; rx1.read(f);) got1.push_back(f);
    };
    std::vector<const test::ExpectedFrame*> sent0, sent1;
    const int64_t t0 = monotonicNs();
    for (const auto& e : recording) {
        const bool isFd = proto::payloadLength(e.message.type) > 8;
        SocketCanTransport& t = isFd ? fd : classic;
        ASSERT_EQ(t.send(e.message, monotonicNs()), 0);
        (isFd ? sent1 : sent0).push_back(&e);
        drain();
    }
    while (classic.flush(monotonicNs()) > 0 || fd.flush(monotonicNs()) > 0) {
        drain();
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    const double seconds = double(monotonicNs() - t0) * 1e-9;
    waitFor([&] { return got0.size() >= sent0.size() && got1.size() >= sent1.size(); }, drain);
    EXPECT_EQ(classic.counters().dropped + fd.counters().dropped, 0u);
    // Rate limit: no faster than kRate after the initial burst.
    EXPECT_GE(seconds, double(sent0.size() - kBurst) / kRate * 0.98);
    std::printf("vcan: %zu classic frames (rate-limited to %u/s) in %.3f s, %zu FD frames\n", sent0.size(), kRate,
                seconds, sent1.size());

    // The firmware decoder (shared header, controller side) on an independent socket.
    ASSERT_EQ(got0.size(), sent0.size());
    ASSERT_EQ(got1.size(), sent1.size());
    fw::GripperController controller(fw::defaultControllerConfig());
    fw::ProtocolReceiver receiver(fw::defaultReceiverConfig(), controller);
    auto check = [&](const std::vector<CanFrame>& got, const std::vector<const test::ExpectedFrame*>& sent) {
        for (size_t i = 0; i < got.size(); ++i) {
            proto::Message m{};
            ASSERT_EQ(proto::decodeCanFrame(proto::kDefaultBaseId, proto::Receiver::kController, got[i], m),
                      proto::DecodeStatus::kOk) << i;
            ASSERT_EQ(m.type, sent[i]->message.type) << i;
            uint8_t a[64] = {}, b[64] = {};
            const size_t n = proto::encodePayload(m, a);
            proto::encodePayload(sent[i]->message, b);
            ASSERT_EQ(0, std::memcmp(a, b, n)) << "frame " << i << " changed on the way";
            receiver.onCanFrame(uint32_t(i), got[i]);
        }
    };
    check(got0, sent0);
    check(got1, sent1);
    EXPECT_EQ(receiver.counters().rejected, 0u);
    EXPECT_EQ(receiver.counters().accepted, got0.size() + got1.size());

    // candump saw every frame; its hex decoded through the DBC equals the recorded values.
    candump.sync(marker, 0x7FE);
    const test::Dbc dbc = test::loadDbc(std::string(STEREOTRACK_SOURCE_DIR) + "/docs/stereotrack.dbc");
    std::istringstream lines(candump.text());
    std::string line;
    size_t i0 = 0, i1 = 0, checkedSignals = 0;
    while (std::getline(lines, line)) {
        std::string iface;
        CanFrame f{};
        ASSERT_TRUE(parseCandumpLine(line, iface, f)) << line;
        if (f.id >= 0x7FE) continue;  // markers
        const test::ExpectedFrame* e = iface == "vcan0" ? sent0.at(i0++) : sent1.at(i1++);
        ASSERT_EQ(f.id, proto::canId({proto::kDefaultBaseId, 0}, e->message.type)) << line;
        ASSERT_EQ(f.fd, iface == "vcan1" && f.len > 8) << line;
        const auto& d = dbc.messages.at(f.id);
        ASSERT_EQ(f.len, d.length) << line;
        for (const auto& s : d.signals) {
            double diff = s.physical(f.data) - e->physical.at(s.name);
            if (s.unit == "deg") diff = std::remainder(diff, 360.0);
            ASSERT_LE(std::fabs(diff), s.factor / 2 * (1 + 1e-9)) << d.name << "." << s.name << " in " << line;
            ++checkedSignals;
        }
    }
    EXPECT_EQ(i0, sent0.size()) << "candump missed classic frames";
    EXPECT_EQ(i1, sent1.size()) << "candump missed FD frames";
    std::printf("candump: %zu + %zu frames, %zu signals within half an LSB\n", i0, i1, checkedSignals);
}

TEST(CanVm, CommandsForThisBoxAreDispatched) {
    REQUIRE_VCAN();
    SocketCanTransport box;
    ASSERT_EQ(box.open(CanConfig{"vcan0", false, {0x300, 2}}), 0);
    RawSocket controller("vcan0");
    uint8_t d[8];
    proto::encode(proto::Command{proto::CommandCode::kArm, 0, {}}, d);
    ASSERT_TRUE(controller.write(proto::canId({0x300, 2}, proto::MessageType::kCommand), d, 8));
    ASSERT_TRUE(controller.write(proto::canId({0x300, 1}, proto::MessageType::kCommand), d, 8));  // other box
    proto::encode(proto::Command{proto::CommandCode::kSelectProfile, 3, {}}, d);
    ASSERT_TRUE(controller.write(proto::canId({0x300, 2}, proto::MessageType::kCommand), d, 8));
    d[0] = 0x09;  // no such command
    ASSERT_TRUE(controller.write(proto::canId({0x300, 2}, proto::MessageType::kCommand), d, 8));
    ASSERT_TRUE(controller.write(proto::canId({0x300, 2}, proto::MessageType::kCommand), d, 7));
    std::vector<proto::Command> got;
    for (int i = 0; i < 2000 && box.counters().received + box.counters().rejected < 4; ++i) {
        box.poll([&](const proto::Command& c) { got.push_back(c); }, monotonicNs());
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[0].code, proto::CommandCode::kArm);
    EXPECT_EQ(got[1].code, proto::CommandCode::kSelectProfile);
    EXPECT_EQ(got[1].arg, 3);
    EXPECT_EQ(box.counters().rejected, 2u);
}

TEST(CanVm, ClassicConfigurationRefusesFdAndUnknownInterfaces) {
    REQUIRE_VCAN();
    SocketCanTransport t;
    EXPECT_EQ(t.open(CanConfig{"vcan0", true}), -EPROTONOSUPPORT) << "vcan0 has the classic MTU";
    EXPECT_EQ(t.open(CanConfig{"nosuchcan", false}), -ENODEV);
    ASSERT_EQ(t.open(CanConfig{"vcan0", false}), 0);
    proto::Message m{};
    m.type = proto::MessageType::kTargetFd;
    EXPECT_EQ(t.send(m, monotonicNs()), -EINVAL);
}

TEST(CanVm, EnobufsKeepsFramesQueuedAndDropsTheOldest) {
    REQUIRE_VCAN();
    // A token-bucket qdisc that drains 10 kbit/s: the device queue overflows and the
    // kernel answers ENOBUFS, as a real controller's queue does on a saturated bus.
    ASSERT_EQ(sh("tc qdisc add dev vcan2 root tbf rate 10kbit burst 200 limit 300"), 0);
    SocketCanTransport box;
    ASSERT_EQ(box.open(CanConfig{"vcan2", false, {proto::kDefaultBaseId, 0}, 32}), 0);
    RawSocket rx("vcan2");
    int64_t slowest = 0;
    const int64_t start = monotonicNs();
    for (uint32_t i = 0; i < 2000; ++i) {
        proto::Message m{};
        m.type = proto::MessageType::kFrameInfo;
        m.frameInfo = proto::FrameInfo{i, 0, 0, 0};
        const int64_t t = monotonicNs();
        ASSERT_EQ(box.send(m, t), 0);
        slowest = std::max(slowest, monotonicNs() - t);
    }
    const int64_t total = monotonicNs() - start;
    EXPECT_GT(box.counters().kernelFull, 0u) << "ENOBUFS was not provoked";
    EXPECT_GT(box.counters().dropped, 1000u);
    EXPECT_EQ(box.queued(), 32u);
    std::printf("ENOBUFS: %lu refusals, %lu dropped, 2000 sends in %.1f ms (slowest %.3f ms)\n",
                (unsigned long)box.counters().kernelFull, (unsigned long)box.counters().dropped, total * 1e-6,
                slowest * 1e-6);
    // send() did not wait for the bus: a blocking write would have waited for the qdisc
    // (~80 frames/s) instead of being refused, and the queue would never have overflowed.
    // Bus free again: the queue drains and ends with the newest frame.
    ASSERT_EQ(sh("tc qdisc del dev vcan2 root"), 0);
    waitFor([&] { return box.queued() == 0; }, [&] { box.flush(monotonicNs()); });
    EXPECT_EQ(box.queued(), 0u);
    std::vector<uint32_t> seqs;
    waitFor([&] { return !seqs.empty() && seqs.back() == 1999u; },
            [&] {
                for (CanFrame f{}; rx.read(f);) seqs.push_back(proto::detail::get32(f.data));
            });
    ASSERT_FALSE(seqs.empty());
    EXPECT_EQ(seqs.back(), 1999u);
    EXPECT_EQ(box.counters().sent + box.counters().dropped, 2000u);
}

TEST(CanVm, BusOffStopsSendingUntilRecovery) {
    REQUIRE_VCAN();
    SocketCanTransport box;
    CanConfig cfg{"vcan0", false, {proto::kDefaultBaseId, 0}, 8};
    cfg.busOffRetryMs = 200;
    ASSERT_EQ(box.open(cfg), 0);
    RawSocket bus("vcan0");
    const uint8_t busOff[8] = {};
    ASSERT_TRUE(bus.write(CAN_ERR_FLAG | CAN_ERR_BUSOFF, busOff, 8)) << "error frame injection";
    int64_t offAt = 0;  // the clock the transport saw the error frame at
    for (int i = 0; i < 1000 && box.state() != BusState::kBusOff; ++i) {
        offAt = monotonicNs();
        box.poll([](const proto::Command&) {}, offAt);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_EQ(box.state(), BusState::kBusOff);
    EXPECT_EQ(box.counters().busOffEvents, 1u);
    for (uint32_t i = 0; i < 20; ++i) {
        proto::Message m{};
        m.type = proto::MessageType::kFrameInfo;
        m.frameInfo = proto::FrameInfo{i, 0, 0, 0};
        ASSERT_EQ(box.send(m, offAt), 0);
    }
    EXPECT_EQ(box.counters().sent, 0u) << "nothing written while bus-off";
    EXPECT_EQ(box.queued(), 8u);
    EXPECT_EQ(box.counters().dropped, 12u);
    EXPECT_EQ(box.flush(offAt + 100'000'000), 8) << "still before the retry time";
    // After the retry interval the probe goes through: recovered, the newest 8 frames sent.
    EXPECT_EQ(box.flush(offAt + 250'000'000), 0);
    EXPECT_EQ(box.state(), BusState::kActive);
    EXPECT_EQ(box.counters().recoveries, 1u);
    EXPECT_EQ(box.counters().sent, 8u);
    // Controller state reports and an explicit restart.
    uint8_t passive[8] = {};
    passive[1] = CAN_ERR_CRTL_TX_PASSIVE;
    ASSERT_TRUE(bus.write(CAN_ERR_FLAG | CAN_ERR_CRTL, passive, 8));
    ASSERT_TRUE(bus.write(CAN_ERR_FLAG | CAN_ERR_BUSOFF, busOff, 8));
    ASSERT_TRUE(bus.write(CAN_ERR_FLAG | CAN_ERR_RESTARTED, busOff, 8));
    for (int i = 0; i < 1000 && box.counters().errorFrames < 4; ++i) {
        box.poll([](const proto::Command&) {}, monotonicNs());
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    EXPECT_EQ(box.counters().errorFrames, 4u);
    EXPECT_EQ(box.counters().busOffEvents, 2u);
    EXPECT_EQ(box.state(), BusState::kActive) << "CAN_ERR_RESTARTED recovers at once";
    EXPECT_EQ(box.counters().recoveries, 2u);
}

TEST(CanVm, InterfaceDownIsSurvived) {
    REQUIRE_VCAN();
    SocketCanTransport box;
    CanConfig cfg{"vcan3", false, {proto::kDefaultBaseId, 0}, 4};
    cfg.busOffRetryMs = 50;
    ASSERT_EQ(box.open(cfg), 0);
    ASSERT_EQ(sh("ip link set vcan3 down"), 0);
    proto::Message m{};
    m.type = proto::MessageType::kFrameInfo;
    for (uint32_t i = 0; i < 10; ++i) {
        m.frameInfo.sequence = i;
        ASSERT_EQ(box.send(m, monotonicNs()), 0);
    }
    EXPECT_EQ(box.state(), BusState::kDown);
    EXPECT_EQ(box.queued(), 4u);
    ASSERT_EQ(sh("ip link set vcan3 up"), 0);
    RawSocket rx("vcan3");
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    EXPECT_EQ(box.flush(monotonicNs()), 0);
    EXPECT_EQ(box.state(), BusState::kActive);
    EXPECT_EQ(box.counters().recoveries, 1u);
    std::vector<uint32_t> seqs;
    waitFor([&] { return seqs.size() >= 4; },
            [&] {
                for (CanFrame f{}; rx.read(f);) seqs.push_back(proto::detail::get32(f.data));
            });
    EXPECT_EQ(seqs, (std::vector<uint32_t>{6, 7, 8, 9}));
}

}  // namespace
}  // namespace st::link
