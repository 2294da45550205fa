// A stand-in for st-libcamera-helper below the LibcameraSource's thinnest interface, its
// socket protocol (capture/libcamera_protocol.h), so that the source's own handling
// (mapping passed buffers, recycling, a child dying, respawn with backoff, numbering
// across reconnects) runs on the build host, which has no camera. The real helper
// against a real libcamera camera is libcamera_vm_test (vimc).
//
// The "camera" is present while the file $ST_FAKE_CAMERA exists. Buffers are memfds
// (GREY 64x48, each filled with its index + 1). A frame is reported for every buffer at
// start and again each time the parent releases it. When the file vanishes mid-stream
// the helper aborts, as libcamera 0.0.3 does after an unplug.
#include <poll.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include "capture/libcamera_protocol.h"
#include "core/pixel_format.h"

namespace ipc = st::libcamera_ipc;

namespace {

constexpr int kSocket = ipc::kHelperSocketFd;
constexpr int kWidth = 64, kHeight = 48;

template <typename Message>
void sendMessage(const Message& m, const int* fds = nullptr, int fdCount = 0) {
    if (!ipc::sendMessage(kSocket, m, fds, fdCount)) _exit(0);
}

bool cameraPresent() {
    const char* file = std::getenv("ST_FAKE_CAMERA");
    return file && access(file, F_OK) == 0;
}

uint32_t gSequence = 0;

void frameDone(int index) {
    ipc::FrameDone f;
    f.index = index;
    f.ok = 1;
    f.sequence = gSequence++;
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    f.timestampNs = int64_t(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    sendMessage(f);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 10 || std::string(argv[1]) != "stream") return 2;
    if (!cameraPresent()) {
        ipc::Error e;
        e.error = -ENODEV;
        std::snprintf(e.text, sizeof e.text, "fake: no camera '%s'", argv[2]);
        sendMessage(e);
        return 1;
    }
    const int buffers = std::atoi(argv[8]);
    ipc::Configured c;
    c.format = int(st::PixelFormat::kGrey);
    c.width = kWidth;
    c.height = kHeight;
    c.stride = kWidth;
    c.buffers = buffers;
    std::snprintf(c.cameraId, sizeof c.cameraId, "%s", argv[2]);
    int fds[ipc::kMaxBuffers];
    for (int i = 0; i < buffers; ++i) {
        fds[i] = memfd_create("fake-frame", MFD_CLOEXEC);
        if (fds[i] < 0 || ftruncate(fds[i], kWidth * kHeight) < 0) return 3;
        void* p = mmap(nullptr, kWidth * kHeight, PROT_WRITE, MAP_SHARED, fds[i], 0);
        if (p == MAP_FAILED) return 3;
        std::memset(p, i + 1, kWidth * kHeight);
        munmap(p, kWidth * kHeight);
        c.length[i] = kWidth * kHeight;
    }
    sendMessage(c, fds, buffers);
    for (int i = 0; i < buffers; ++i) frameDone(i);
    while (true) {
        pollfd p{kSocket, POLLIN, 0};
        const int n = poll(&p, 1, 5);
        if (!cameraPresent()) {  // as libcamera 0.0.3 after an unplug; no core file
            const rlimit none{0, 0};
            setrlimit(RLIMIT_CORE, &none);
            abort();
        }
        if (n <= 0) continue;
        ipc::Release r;
        const ssize_t got = recv(kSocket, &r, sizeof r, 0);
        if (got <= 0) return 0;  // the parent stopped us
        if (got == ssize_t(sizeof r) && r.type == ipc::Type::kRelease) frameDone(r.index);
    }
}
