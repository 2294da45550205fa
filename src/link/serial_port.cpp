#include "link/serial_port.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "link/line_format.h"

namespace st::link {

bool baudToSpeed(int baud, unsigned& speed) {
    switch (baud) {
        case 9600: speed = B9600; return true;
        case 19200: speed = B19200; return true;
        case 38400: speed = B38400; return true;
        case 57600: speed = B57600; return true;
        case 115200: speed = B115200; return true;
        case 230400: speed = B230400; return true;
        case 460800: speed = B460800; return true;
        case 500000: speed = B500000; return true;
        case 921600: speed = B921600; return true;
        case 1000000: speed = B1000000; return true;
        case 2000000: speed = B2000000; return true;
        case 3000000: speed = B3000000; return true;
        default: return false;
    }
}

SerialPort::~SerialPort() { close(); }

void SerialPort::close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

int SerialPort::open(const SerialConfig& config) {
    close();
    const int fd = ::open(config.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return -errno;
    return adopt(fd, config);
}

int SerialPort::adopt(int fd, const SerialConfig& config) {
    if (fd != fd_) close();
    fd_ = fd;
    const int r = configure(config);
    if (r < 0) close();
    return r;
}

int SerialPort::configure(const SerialConfig& config) {
    unsigned speed = 0;
    if (!baudToSpeed(config.baud, speed) || config.queuePackets == 0) return -EINVAL;
    const int flags = fcntl(fd_, F_GETFL);
    if (flags < 0 || fcntl(fd_, F_SETFL, flags | O_NONBLOCK) < 0) return -errno;
    termios t{};
    if (tcgetattr(fd_, &t) < 0) return -errno;
    // Raw: no line editing, echo, signals, CR/LF translation or software flow control;
    // 8 data bits, no parity, one stop bit, receiver on, modem lines ignored.
    cfmakeraw(&t);
    t.c_cflag &= ~tcflag_t(CSTOPB | PARENB | CRTSCTS | CSIZE);
    t.c_cflag |= CS8 | CREAD | CLOCAL;
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (cfsetispeed(&t, speed) < 0 || cfsetospeed(&t, speed) < 0) return -errno;
    if (tcsetattr(fd_, TCSANOW, &t) < 0) return -errno;
    config_ = config;
    queue_.assign(config.queuePackets, Slot{});
    queueHead_ = queueCount_ = headWritten_ = 0;
    deframer_ = proto::SerialDeframer{};
    lineBuffer_.clear();
    return 0;
}

void SerialPort::push(const uint8_t* bytes, size_t len) {
    if (len > sizeof(Slot::bytes)) len = sizeof(Slot::bytes);
    const size_t cap = queue_.size();
    if (queueCount_ == cap) {
        ++counters_.dropped;
        if (headWritten_ == 0) {
            queueHead_ = (queueHead_ + 1) % cap;  // drop the oldest
            --queueCount_;
        } else if (queueCount_ >= 2) {
            // The oldest is half written (dropping it would corrupt the stream): drop the
            // next oldest instead.
            for (size_t k = 1; k + 1 < queueCount_; ++k)
                queue_[(queueHead_ + k) % cap] = queue_[(queueHead_ + k + 1) % cap];
            --queueCount_;
        } else {
            return;  // a one-slot queue mid-write: the new packet is the one lost
        }
    }
    Slot& s = queue_[(queueHead_ + queueCount_) % queue_.size()];
    std::memcpy(s.bytes, bytes, len);
    s.len = uint16_t(len);
    ++queueCount_;
}

int SerialPort::send(const proto::Message& message) {
    if (fd_ < 0) return -ENOTCONN;
    if (proto::payloadLength(message.type) == 0) return -EINVAL;
    proto::Message m = message;
    m.node = config_.node;
    if (config_.mode == SerialMode::kBinary) {
        uint8_t wire[proto::kMaxWireFrame];
        const size_t n = proto::encodeSerialPacket(m, wire);
        push(wire, n);
    } else {
        const std::string line = formatLine(m);
        push(reinterpret_cast<const uint8_t*>(line.data()), line.size());
    }
    const int r = flush();
    return r < 0 ? r : 0;
}

int SerialPort::flush() {
    while (queueCount_ > 0) {
        Slot& s = queue_[queueHead_];
        const ssize_t n = ::write(fd_, s.bytes + headWritten_, s.len - headWritten_);
        if (n < 0) {
            if (errno == EAGAIN || errno == EINTR) return int(queueCount_);
            ++counters_.writeErrors;
            return -errno;
        }
        headWritten_ += size_t(n);
        if (headWritten_ < s.len) return int(queueCount_);
        headWritten_ = 0;
        queueHead_ = (queueHead_ + 1) % queue_.size();
        --queueCount_;
        ++counters_.sent;
    }
    return 0;
}

void SerialPort::handleLine(const std::string& line, const MessageHandler& handler, int& delivered) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) return;
    std::string error;
    const auto cmd = parseCommandLine(line, error);
    if (!cmd) {
        ++counters_.badLines;
        const std::string reply = "ERR " + error + "\n";
        push(reinterpret_cast<const uint8_t*>(reply.data()), reply.size());
        return;
    }
    proto::Message m{};
    m.type = proto::MessageType::kCommand;
    m.node = config_.node;
    m.command = *cmd;
    ++counters_.received;
    ++delivered;
    handler(m);
}

int SerialPort::poll(const MessageHandler& handler) {
    if (fd_ < 0) return -ENOTCONN;
    int delivered = 0;
    uint8_t buf[512];
    for (;;) {
        const ssize_t n = ::read(fd_, buf, sizeof(buf));
        if (n < 0) {
            if (errno == EAGAIN || errno == EINTR) break;
            return -errno;
        }
        if (n == 0) break;
        counters_.bytesIn += uint64_t(n);
        for (ssize_t i = 0; i < n; ++i) {
            if (config_.mode == SerialMode::kBinary) {
                proto::Message m{};
                if (deframer_.push(buf[i], m)) {
                    ++counters_.received;
                    ++delivered;
                    handler(m);
                }
            } else if (buf[i] == '\n') {
                handleLine(lineBuffer_, handler, delivered);
                lineBuffer_.clear();
            } else if (lineBuffer_.size() < 256) {
                lineBuffer_ += char(buf[i]);
            }
        }
    }
    flush();
    return delivered;
}

}  // namespace st::link
