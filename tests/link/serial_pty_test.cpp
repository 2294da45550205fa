// The serial transport over real pseudo-terminals (posix_openpt): raw mode and baud,
// the recorded pose sequence through COBS + CRC framing with injected corruption and
// truncation (detected, resynchronised, nothing wrong accepted, values within
// quantization via the DBC), commands back, line mode, and a full queue dropping oldest.

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "dbc_reader.h"
#include "link/serial_port.h"
#include "pose_sequence.h"

namespace st::link {
namespace {

struct Pty {
    int master = -1;
    std::string slave;
    Pty() {
        master = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
        if (master < 0 || grantpt(master) < 0 || unlockpt(master) < 0) return;
        slave = ptsname(master);
        // The master side carries raw bytes too: no echo or translation of what we inject.
        termios t{};
        tcgetattr(master, &t);
        cfmakeraw(&t);
        tcsetattr(master, TCSANOW, &t);
    }
    ~Pty() {
        if (master >= 0) close(master);
    }
    std::vector<uint8_t> readAll() const {
        std::vector<uint8_t> out;
        uint8_t buf[4096];
        for (;;) {
            const ssize_t n = read(master, buf, sizeof(buf));
            if (n <= 0) break;
            out.insert(out.end(), buf, buf + n);
        }
        return out;
    }
    void writeAll(const uint8_t* p, size_t n) const {
        while (n > 0) {
            const ssize_t w = write(master, p, n);
            if (w < 0 && errno == EAGAIN) {
                pollfd pfd{master, POLLOUT, 0};
                ::poll(&pfd, 1, 100);
                continue;
            }
            ASSERT_GT(w, 0) << strerror(errno);
            p += w;
            n -= size_t(w);
        }
    }
    void writeText(const std::string& s) const { writeAll(reinterpret_cast<const uint8_t*>(s.data()), s.size()); }
};

#define REQUIRE_PTY(p) \
    if ((p).slave.empty()) GTEST_SKIP() << "no pseudo-terminals here"

// Polls `step` until `done` or a generous deadline (pty data moves through a kernel work
// queue, which a loaded machine may delay).
template <class Done, class Step>
bool waitFor(Done done, Step step, double seconds = 10) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!done()) {
        if (std::chrono::steady_clock::now() > end) return false;
        step();
        usleep(1000);
    }
    return true;
}

TEST(SerialPty, OpensInRawModeAtTheConfiguredBaud) {
    Pty pty;
    REQUIRE_PTY(pty);
    SerialPort port;
    ASSERT_EQ(port.open(SerialConfig{pty.slave, 460800}), 0);
    termios t{};
    ASSERT_EQ(tcgetattr(port.fd(), &t), 0);
    EXPECT_EQ(t.c_lflag & (ICANON | ECHO | ISIG | IEXTEN), 0u);
    EXPECT_EQ(t.c_iflag & (ICRNL | INLCR | IXON | ISTRIP), 0u);
    EXPECT_EQ(t.c_oflag & OPOST, 0u);
    EXPECT_EQ(t.c_cflag & CSIZE, tcflag_t(CS8));
    EXPECT_EQ(t.c_cflag & PARENB, 0u);
    EXPECT_EQ(cfgetospeed(&t), speed_t(B460800));
    EXPECT_EQ(cfgetispeed(&t), speed_t(B460800));
    EXPECT_NE(fcntl(port.fd(), F_GETFL) & O_NONBLOCK, 0);

    SerialPort bad;
    EXPECT_EQ(bad.open(SerialConfig{pty.slave, 12345}), -EINVAL);
    EXPECT_EQ(bad.open(SerialConfig{"/nonexistent/tty", 115200}), -ENOENT);
    EXPECT_EQ(bad.open(SerialConfig{"/dev/null", 115200}), -ENOTTY);
    EXPECT_FALSE(bad.isOpen());
}

bool sameMessage(const proto::Message& a, const proto::Message& b) {
    uint8_t pa[proto::kMaxPayload] = {}, pb[proto::kMaxPayload] = {};
    const size_t na = proto::encodePayload(a, pa), nb = proto::encodePayload(b, pb);
    return a.type == b.type && na == nb && std::memcmp(pa, pb, na) == 0;
}

TEST(SerialPty, RecordedSequenceSurvivesCorruptionAndTruncation) {
    Pty boxSide, controllerSide;
    REQUIRE_PTY(boxSide);
    REQUIRE_PTY(controllerSide);
    SerialPort box, controller;
    ASSERT_EQ(box.open(SerialConfig{boxSide.slave, 921600, SerialMode::kBinary, 2, 256}), 0);
    ASSERT_EQ(controller.open(SerialConfig{controllerSide.slave, 921600}), 0);
    const auto recording = test::recordedSequence(120, 3);
    const test::Dbc dbc = test::loadDbc(std::string(STEREOTRACK_SOURCE_DIR) + "/docs/stereotrack.dbc");

    std::mt19937 rng(77);
    std::vector<bool> intact(recording.size(), true);
    std::vector<proto::Message> received;
    size_t corrupted = 0, truncated = 0, sentIndex = 0, bytesPassedOn = 0;
    std::vector<uint8_t> pending;  // bytes read from the box, split into packets at 0x00
    auto pump = [&] {
        const auto bytes = boxSide.readAll();
        for (uint8_t b : bytes) {
            pending.push_back(b);
            if (b != 0) continue;
            // One whole packet from the box: maybe damage it, then pass it on.
            const size_t index = sentIndex++;
            const unsigned fate = rng() % 20;
            if (fate == 0) {
                pending[rng() % (pending.size() - 1)] ^= uint8_t(1u << (rng() % 8));
                intact[index] = false;
                ++corrupted;
            } else if (fate == 1) {
                pending.resize(1 + rng() % (pending.size() - 1));  // tail and delimiter lost
                intact[index] = false;
                ++truncated;
            } else if (fate == 2) {
                const uint8_t noise[] = {0x13, 0x00, 0x7E, 0x55, 0x00};  // line noise between packets
                controllerSide.writeAll(noise, sizeof(noise));
                bytesPassedOn += sizeof(noise);
            }
            controllerSide.writeAll(pending.data(), pending.size());
            bytesPassedOn += pending.size();
            pending.clear();
        }
        controller.poll([&](const proto::Message& m) { received.push_back(m); });
    };
    for (const auto& e : recording) {
        ASSERT_EQ(box.send(e.message), 0);
        while (box.flush() > 0) pump();
        pump();
    }
    // Until the controller has seen the last packet's delimiter (or its remains).
    ASSERT_TRUE(waitFor([&] { return controller.counters().bytesIn == bytesPassedOn; }, pump))
        << "the controller side did not receive every byte passed on";
    ASSERT_EQ(sentIndex, recording.size()) << "every packet left the box";
    EXPECT_EQ(box.counters().dropped, 0u);

    // Everything accepted is an intact packet, in order, with its values.
    size_t cursor = 0, matchedIntact = 0;
    for (const auto& m : received) {
        while (cursor < recording.size() && !(intact[cursor] && sameMessage(m, recording[cursor].message))) ++cursor;
        ASSERT_LT(cursor, recording.size()) << "accepted a message that was not sent intact";
        EXPECT_EQ(m.node, 2);
        const auto& expected = recording[cursor];
        uint8_t payload[proto::kMaxPayload] = {};
        proto::encodePayload(m, payload);
        const auto& d = dbc.messages.at(proto::canId(proto::CanAddress{proto::kDefaultBaseId, 0}, m.type));
        for (const auto& s : d.signals) {
            double diff = s.physical(payload) - expected.physical.at(s.name);
            if (s.unit == "deg") diff = std::remainder(diff, 360.0);
            ASSERT_LE(std::fabs(diff), s.factor / 2 * (1 + 1e-9)) << d.name << "." << s.name;
        }
        ++matchedIntact;
        ++cursor;
    }
    const size_t intactCount = size_t(std::count(intact.begin(), intact.end(), true));
    const auto& c = controller.deframer().counters();
    std::printf("serial: %zu packets, %zu corrupted, %zu truncated, %zu accepted of %zu intact; "
                "crc %u cobs %u short %u payload %u\n",
                recording.size(), corrupted, truncated, received.size(), intactCount, c.crcErrors, c.cobsErrors,
                c.tooShort, c.badPayload);
    EXPECT_GT(corrupted, 50u);
    EXPECT_GT(truncated, 50u);
    // A truncated packet merges with the next one, so that one is lost too; nothing else.
    EXPECT_GE(received.size(), intactCount - truncated);
    EXPECT_GE(c.crcErrors + c.cobsErrors + c.tooShort + c.badPayload, corrupted / 2 + truncated);
    EXPECT_EQ(matchedIntact, received.size());
}

TEST(SerialPty, CommandsFromTheControllerReachTheBox) {
    Pty pty;
    REQUIRE_PTY(pty);
    SerialPort box;
    ASSERT_EQ(box.open(SerialConfig{pty.slave, 115200, SerialMode::kBinary, 1}), 0);
    proto::Message cmd{};
    cmd.type = proto::MessageType::kCommand;
    cmd.node = 1;
    cmd.command = proto::Command{proto::CommandCode::kSetDesiredPosition, 0, proto::positionRaw(0.1, -0.2, 0.9)};
    uint8_t wire[proto::kMaxWireFrame];
    const size_t n = proto::encodeSerialPacket(cmd, wire);
    pty.writeAll(wire, n);
    std::vector<proto::Message> got;
    waitFor([&] { return !got.empty(); }, [&] { box.poll([&](const proto::Message& m) { got.push_back(m); }); });
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].type, proto::MessageType::kCommand);
    EXPECT_TRUE(got[0].command == cmd.command);
}

std::string readLines(const Pty& pty, size_t lines) {
    std::string text;
    waitFor([&] { return size_t(std::count(text.begin(), text.end(), '\n')) >= lines; },
            [&] {
                const auto b = pty.readAll();
                text.append(b.begin(), b.end());
            });
    return text;
}

TEST(SerialPty, LineModeIsReadableAndTakesTypedCommands) {
    Pty pty;
    REQUIRE_PTY(pty);
    SerialPort box;
    ASSERT_EQ(box.open(SerialConfig{pty.slave, 115200, SerialMode::kLine, 0}), 0);
    proto::Message m{};
    m.type = proto::MessageType::kTargetPosition;
    m.targetPosition = proto::TargetPosition{3, 17, proto::positionRaw(0.123375, -0.5, 1.25)};
    ASSERT_EQ(box.send(m), 0);
    m.type = proto::MessageType::kHeartbeat;
    m.heartbeat = proto::Heartbeat{42, proto::Profile::kServo, true, true, 0x1F, 6000, 0};
    ASSERT_EQ(box.send(m), 0);
    EXPECT_EQ(readLines(pty, 2),
              "TPOS node=0 id=3 seq=17 x=0.123375 y=-0.500000 z=1.250000\n"
              "HB node=0 n=42 profile=servo armed=1 tracking=1 health=0x1f fps=60.00 errors=0x0000\n");

    pty.writeText("arm\r\nPROFILE mocap\nbogus 1\ngoto 0.1 0.2\nreinit 7\n");
    std::vector<proto::Command> got;
    waitFor([&] { return got.size() >= 3 && box.counters().badLines >= 2; },
            [&] { box.poll([&](const proto::Message& msg) { got.push_back(msg.command); }); });
    ASSERT_EQ(got.size(), 3u);
    EXPECT_EQ(got[0].code, proto::CommandCode::kArm);
    EXPECT_EQ(got[1].code, proto::CommandCode::kSelectProfile);
    EXPECT_EQ(got[1].arg, uint8_t(proto::Profile::kMocap));
    EXPECT_EQ(got[2].code, proto::CommandCode::kReinitTargets);
    EXPECT_EQ(got[2].arg, 7);
    EXPECT_EQ(box.counters().badLines, 2u);
    const std::string replies = readLines(pty, 2);
    EXPECT_NE(replies.find("ERR expected arm, disarm, profile, reinit or goto, got 'bogus'"), std::string::npos)
        << replies;
    EXPECT_NE(replies.find("ERR goto: expected three numbers"), std::string::npos) << replies;
}

TEST(SerialPty, FullQueueDropsOldestWithoutBlocking) {
    Pty pty;
    REQUIRE_PTY(pty);
    SerialPort box;
    ASSERT_EQ(box.open(SerialConfig{pty.slave, 115200, SerialMode::kBinary, 0, 8}), 0);
    // Nobody reads the master: the pty buffer fills, then the queue.
    const int kMessages = 20000;
    for (int i = 0; i < kMessages; ++i) {
        proto::Message m{};
        m.type = proto::MessageType::kFrameInfo;
        m.frameInfo = proto::FrameInfo{uint32_t(i), 0, 0, 0};
        ASSERT_EQ(box.send(m), 0);
    }
    EXPECT_GT(box.counters().dropped, 0u);
    EXPECT_EQ(box.queued(), 8u);
    // Drain: the stream is clean (no packet cut by a drop) and ends with the newest.
    proto::SerialDeframer d;
    std::vector<uint32_t> seqs;
    waitFor([&] { return !seqs.empty() && seqs.back() == uint32_t(kMessages - 1); },
            [&] {
                box.flush();
                for (uint8_t b : pty.readAll()) {
                    proto::Message m{};
                    if (d.push(b, m)) seqs.push_back(m.frameInfo.sequence);
                }
            });
    ASSERT_FALSE(seqs.empty());
    EXPECT_EQ(seqs.back(), uint32_t(kMessages - 1));
    EXPECT_EQ(d.counters().crcErrors + d.counters().cobsErrors + d.counters().tooShort, 0u);
    EXPECT_EQ(box.counters().sent + box.counters().dropped, uint64_t(kMessages));
    EXPECT_EQ(seqs.size(), box.counters().sent);
    for (size_t i = 1; i < seqs.size(); ++i) ASSERT_LT(seqs[i - 1], seqs[i]) << "order kept";
}

}  // namespace
}  // namespace st::link
