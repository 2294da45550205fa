// Parts of the V4L2 source that need no device: names, formats, error paths.
#include <linux/videodev2.h>

#include <cerrno>

#include <gtest/gtest.h>

#include "capture/v4l2_device.h"
#include "capture/v4l2_source.h"

namespace st {
namespace {

V4l2Config device(const char* name) {
    V4l2Config c;
    c.device = name;
    return c;
}

TEST(V4l2Names, MalformedNamesAreRejectedAndAbsentOnesAreNoDevice) {
    std::string path;
    EXPECT_EQ(resolveV4l2Device("", path), -EINVAL);
    EXPECT_EQ(resolveV4l2Device("video0", path), -EINVAL);
    EXPECT_EQ(resolveV4l2Device("colour:red", path), -EINVAL);
    EXPECT_EQ(resolveV4l2Device("serial:", path), -EINVAL);
    EXPECT_EQ(resolveV4l2Device("/dev/v4l/by-id/usb-no-such-camera-video-index0", path), -ENODEV);
    EXPECT_EQ(resolveV4l2Device("serial:NO-SUCH-SERIAL-0000", path), -ENODEV);
}

TEST(V4l2Names, StableNamePrefersByIdThenSerialThenByPathThenBus) {
    V4l2DeviceInfo d;
    d.busInfo = "usb-0000:00:14.0-1";
    EXPECT_EQ(stableV4l2Name(d), "bus:usb-0000:00:14.0-1");
    d.links = {"/dev/v4l/by-path/pci-0000:00:14.0-usb-0:1:1.0-video-index0"};
    EXPECT_EQ(stableV4l2Name(d), d.links[0]);
    d.serial = "A1B2";
    EXPECT_EQ(stableV4l2Name(d), "serial:A1B2");
    d.links.push_back("/dev/v4l/by-id/usb-Acme_Cam_A1B2-video-index0");
    EXPECT_EQ(stableV4l2Name(d), "/dev/v4l/by-id/usb-Acme_Cam_A1B2-video-index0");
}

TEST(V4l2Formats, FourccsAreTheKernelsOwn) {
    EXPECT_EQ(v4l2FormatFourcc(V4l2Format::kYuyv), uint32_t(V4L2_PIX_FMT_YUYV));
    EXPECT_EQ(v4l2FormatFourcc(V4l2Format::kMjpeg), uint32_t(V4L2_PIX_FMT_MJPEG));
    EXPECT_EQ(v4l2FormatFourcc(V4l2Format::kNv12), uint32_t(V4L2_PIX_FMT_NV12));
    EXPECT_EQ(v4l2FormatFourcc(V4l2Format::kGrey), uint32_t(V4L2_PIX_FMT_GREY));
    EXPECT_EQ(v4l2FormatFourcc(V4l2Format::kRgb24), uint32_t(V4L2_PIX_FMT_RGB24));
    EXPECT_EQ(fourccString(V4L2_PIX_FMT_MJPEG), "MJPG");
    EXPECT_EQ(fourccString(0x01020304), "????");
}

TEST(V4l2Source, AbsentCameraFailsToStartWithItsNameInTheError) {
    V4l2Source src(device("/dev/v4l/by-id/usb-Missing_Cam-video-index0"));
    EXPECT_EQ(src.start(), -ENODEV);
    EXPECT_NE(src.lastError().find("usb-Missing_Cam"), std::string::npos) << src.lastError();
    Frame f;
    EXPECT_EQ(src.next(f, 10), -EINVAL);  // never started
    EXPECT_FALSE(src.connected());
}

TEST(V4l2Source, ANonVideoDeviceIsRefused) {
    V4l2Source src(device("/dev/null"));
    const int r = src.start();
    // Under qemu-user (the cross builds' unit tests) an ioctl the emulator does not
    // translate for that file comes back as -ENOSYS; still a refusal.
    EXPECT_TRUE(r == -EINVAL || r == -ENOTTY || r == -ENOSYS) << r;
    EXPECT_FALSE(src.connected());
}

}  // namespace
}  // namespace st
