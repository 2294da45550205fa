#pragma once
// Serial transport for the wire protocol: a tty in termios raw mode at a configured baud
// rate, non-blocking, carrying COBS + CRC-16 packets (link/protocol/serial_framing.h), or
// in line mode readable text for bring-up (link/line_format.h).
//
// Sending never blocks the caller: packets go into a bounded queue that is written as
// far as the tty accepts; when the queue is full the oldest packet is dropped and
// counted (the newest pose matters more than an old one). Receiving decodes whatever has
// arrived and hands each message (binary) or command (line mode) to a callback.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "link/protocol/serial_framing.h"
#include "link/protocol/stereotrack_protocol.h"

namespace st::link {

enum class SerialMode { kBinary, kLine };

struct SerialConfig {
    std::string device;        // e.g. /dev/ttyS1, /dev/ttyUSB0
    int baud = 115200;
    SerialMode mode = SerialMode::kBinary;
    uint8_t node = 0;          // node byte written into every packet
    size_t queuePackets = 64;  // send queue bound
};

struct SerialCounters {
    uint64_t sent = 0;          // packets (or lines) fully written
    uint64_t dropped = 0;       // dropped from a full queue (oldest first)
    uint64_t received = 0;      // messages or commands delivered to the callback
    uint64_t badLines = 0;      // line mode: lines that did not parse
    uint64_t writeErrors = 0;   // write() failures other than EAGAIN
    uint64_t bytesIn = 0;       // bytes read from the tty
};

// Maps a baud rate to its termios constant; returns false for rates termios lacks.
bool baudToSpeed(int baud, unsigned& speed);

class SerialPort {
public:
    using MessageHandler = std::function<void(const proto::Message&)>;

    SerialPort() = default;
    ~SerialPort();
    SerialPort(const SerialPort&) = delete;
    SerialPort& operator=(const SerialPort&) = delete;

    // Opens config.device and configures it. Returns 0, -EINVAL for an unsupported baud
    // rate or zero queue, or the -errno of open/tcsetattr (e.g. -ENOENT, -ENOTTY).
    [[nodiscard]] int open(const SerialConfig& config);
    // Same on an already open tty (takes ownership of fd); used with pty pairs.
    [[nodiscard]] int adopt(int fd, const SerialConfig& config);
    void close();
    bool isOpen() const { return fd_ >= 0; }
    int fd() const { return fd_; }

    // Queues one message (binary: a packet; line mode: its text line) and writes what
    // the tty takes now. Returns 0, -ENOTCONN when closed, -EINVAL for an unknown type.
    [[nodiscard]] int send(const proto::Message& message);
    // Writes queued bytes as far as the tty accepts. Returns the number of packets still
    // queued, or -errno of a failed write (other than EAGAIN).
    int flush();
    size_t queued() const { return queueCount_; }

    // Reads what has arrived and delivers each valid message (binary mode) or command
    // (line mode, as a Command message) to the handler. Returns the number delivered or
    // -errno of read().
    int poll(const MessageHandler& handler);

    const SerialCounters& counters() const { return counters_; }
    const proto::SerialDeframer& deframer() const { return deframer_; }

private:
    struct Slot {
        uint8_t bytes[256];  // a packet (<= 32 bytes) or a text line
        uint16_t len;
    };
    int configure(const SerialConfig& config);
    void push(const uint8_t* bytes, size_t len);
    void handleLine(const std::string& line, const MessageHandler& handler, int& delivered);

    int fd_ = -1;
    SerialConfig config_;
    std::vector<Slot> queue_;  // ring, sized once at open
    size_t queueHead_ = 0, queueCount_ = 0, headWritten_ = 0;
    proto::SerialDeframer deframer_;
    std::string lineBuffer_;
    SerialCounters counters_;
};

}  // namespace st::link
