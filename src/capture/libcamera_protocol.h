#pragma once
// Messages between LibcameraSource (the stereotrack process) and st-libcamera-helper
// (the child that runs libcamera), one per SOCK_SEQPACKET datagram on the socket pair
// the helper inherits as descriptor kHelperSocketFd. Both ends are built from this
// header in one build, so the layout is the build's own (no versioning needed).
//
// Why a child at all: libcamera 0.0.3 (Debian 12) aborts the process inside
// Camera::stop() when the camera's device vanishes mid-stream; in a child only the
// child dies, and the parent reports it and starts a new child when the camera is back.
#include <sys/socket.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

namespace st::libcamera_ipc {

constexpr int kHelperSocketFd = 3;
constexpr int kMaxBuffers = 16;
constexpr int kMaxText = 480;

enum class Type : uint32_t {
    kConfigured = 1,  // helper -> parent, buffers' dmabuf fds attached (SCM_RIGHTS)
    kError,           // helper -> parent, then the helper exits
    kFrame,           // helper -> parent: a completed request
    kRemoved,         // helper -> parent: the camera went away; the helper exits
    kCamera,          // helper -> parent ("list" mode): one camera
    kListEnd,         // helper -> parent ("list" mode): no more
    kRelease,         // parent -> helper: buffer `index` may be refilled
};

// Pixel formats by stereotrack's PixelFormat numbering (core/pixel_format.h).
struct Configured {
    Type type = Type::kConfigured;
    int32_t format = 0;
    int32_t width = 0, height = 0, stride = 0;
    int32_t buffers = 0;
    // per buffer: bytes to map from offset 0 of its fd (all planes), second plane's offset
    uint64_t length[kMaxBuffers] = {};
    uint64_t plane1Offset[kMaxBuffers] = {};
    char cameraId[256] = {};
};

struct Error {
    Type type = Type::kError;
    int32_t error = 0;  // negative errno, as LibcameraSource::start() returns it
    char text[kMaxText] = {};
};

struct FrameDone {
    Type type = Type::kFrame;
    int32_t index = 0;
    int32_t ok = 0;  // 0: the frame failed (FrameMetadata status), release it unread
    uint32_t sequence = 0;
    int64_t timestampNs = 0;  // CLOCK_MONOTONIC, the V4L2 buffer's stamp
};

struct Camera {
    Type type = Type::kCamera;
    int32_t formatCount = 0;
    int32_t formats[16] = {};
    char id[256] = {};
    char model[128] = {};
};

struct Release {
    Type type = Type::kRelease;
    int32_t index = 0;
};

// Large enough for any message above.
constexpr size_t kMaxMessage = 1024;
static_assert(sizeof(Configured) <= kMaxMessage && sizeof(Error) <= kMaxMessage &&
              sizeof(Camera) <= kMaxMessage);

// Sends one message with up to kMaxBuffers descriptors attached (the helpers' side).
// False when the peer is gone.
template <typename Message>
bool sendMessage(int socket, const Message& m, const int* fds = nullptr, int fdCount = 0) {
    iovec iov{const_cast<Message*>(&m), sizeof m};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int) * kMaxBuffers)] = {};
    if (fdCount > 0) {
        msg.msg_control = control;
        msg.msg_controllen = CMSG_SPACE(sizeof(int) * size_t(fdCount));
        cmsghdr* c = CMSG_FIRSTHDR(&msg);
        c->cmsg_level = SOL_SOCKET;
        c->cmsg_type = SCM_RIGHTS;
        c->cmsg_len = CMSG_LEN(sizeof(int) * size_t(fdCount));
        std::memcpy(CMSG_DATA(c), fds, sizeof(int) * size_t(fdCount));
    }
    while (sendmsg(socket, &msg, MSG_NOSIGNAL) < 0)
        if (errno != EINTR) return false;
    return true;
}

}  // namespace st::libcamera_ipc
