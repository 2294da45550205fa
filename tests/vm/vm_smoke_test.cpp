// Smoke test of the VM harness: this host binary runs unmodified inside the x86-64
// guest (host root over 9p, chroot) and sees the real drivers the guest loaded.
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/videodev2.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

namespace {

TEST(VmSmoke, RunsInsideTheDebianGuestKernel) {
    utsname u{};
    ASSERT_EQ(uname(&u), 0);
    // the guest's kernel (Debian 6.1), not the build machine's
    EXPECT_EQ(std::string(u.release).rfind("6.1.", 0), 0u) << u.release;
}

TEST(VmSmoke, VividCaptureNodeAnswersQuerycap) {
    const int fd = open("/dev/video0", O_RDWR);
    ASSERT_GE(fd, 0) << "/dev/video0: " << strerror(errno);
    v4l2_capability cap{};
    ASSERT_EQ(ioctl(fd, VIDIOC_QUERYCAP, &cap), 0) << strerror(errno);
    EXPECT_STREQ(reinterpret_cast<const char*>(cap.driver), "vivid");
    EXPECT_TRUE(cap.device_caps & V4L2_CAP_VIDEO_CAPTURE);
    EXPECT_TRUE(cap.device_caps & V4L2_CAP_STREAMING);
    close(fd);
}

TEST(VmSmoke, Vcan0CarriesAFrameBackToItsSender) {
    const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    ASSERT_GE(s, 0) << strerror(errno);
    const int one = 1;
    ASSERT_EQ(setsockopt(s, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &one, sizeof one), 0);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex("vcan0"));
    ASSERT_GT(addr.can_ifindex, 0) << "no vcan0";
    ASSERT_EQ(bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0) << strerror(errno);
    can_frame out{};
    out.can_id = 0x123;
    out.len = 3;
    out.data[0] = 0xde;
    out.data[1] = 0xad;
    out.data[2] = 0x01;
    ASSERT_EQ(write(s, &out, sizeof out), ssize_t(sizeof out)) << strerror(errno);
    timeval tv{2, 0};
    setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    can_frame in{};
    ASSERT_EQ(read(s, &in, sizeof in), ssize_t(sizeof in)) << strerror(errno);
    EXPECT_EQ(in.can_id, 0x123u);
    EXPECT_EQ(in.len, 3);
    EXPECT_EQ(in.data[0], 0xde);
    EXPECT_EQ(in.data[2], 0x01);
    close(s);
}

}  // namespace
