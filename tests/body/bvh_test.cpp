#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

#include "body/bvh_writer.h"
#include "body_pose_generator.h"

namespace st::body {
namespace {

// A small independent BVH reader: hierarchy (names, offsets, channels, end sites) and
// motion values; forward kinematics from the channel semantics of the format.
struct BvhJoint {
    std::string name;
    int parent = -1;
    Vec3 offset = Vec3::Zero();
    std::vector<std::string> channels;
    int firstChannel = 0;
    bool hasEndSite = false;
};
struct BvhFile {
    std::vector<BvhJoint> joints;
    int channelCount = 0;
    int frames = 0;
    double frameTime = 0;
    std::vector<std::vector<double>> motion;
};

BvhFile parseBvh(std::istream& in) {
    BvhFile f;
    std::string tok;
    in >> tok;
    if (tok != "HIERARCHY") throw std::runtime_error("no HIERARCHY");
    std::vector<int> stack;
    bool inEndSite = false;
    while (in >> tok && tok != "MOTION") {
        if (tok == "ROOT" || tok == "JOINT") {
            BvhJoint j;
            in >> j.name;
            j.parent = stack.empty() ? -1 : stack.back();
            if ((tok == "ROOT") != stack.empty()) throw std::runtime_error("ROOT misplaced");
            f.joints.push_back(j);
        } else if (tok == "End") {
            in >> tok;  // Site
            if (tok != "Site") throw std::runtime_error("End without Site");
            f.joints.at(stack.back()).hasEndSite = true;
            inEndSite = true;
        } else if (tok == "{") {
            if (!inEndSite) stack.push_back(int(f.joints.size()) - 1);
        } else if (tok == "}") {
            if (inEndSite) inEndSite = false;
            else stack.pop_back();
        } else if (tok == "OFFSET") {
            Vec3 o;
            in >> o.x() >> o.y() >> o.z();
            if (!inEndSite) f.joints.at(stack.back()).offset = o;
        } else if (tok == "CHANNELS") {
            int n;
            in >> n;
            BvhJoint& j = f.joints.at(stack.back());
            j.firstChannel = f.channelCount;
            for (int i = 0; i < n; ++i) {
                in >> tok;
                j.channels.push_back(tok);
            }
            f.channelCount += n;
        } else {
            throw std::runtime_error("unexpected token " + tok);
        }
    }
    if (!stack.empty()) throw std::runtime_error("unbalanced braces");
    in >> tok >> f.frames;  // Frames:
    if (tok != "Frames:") throw std::runtime_error("no Frames:");
    in >> tok >> tok >> f.frameTime;  // Frame Time:
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        std::istringstream ls(line);
        std::vector<double> v;
        double x;
        while (ls >> x) v.push_back(x);
        f.motion.push_back(v);
    }
    return f;
}

std::vector<Vec3> bvhForwardKinematics(const BvhFile& f, const std::vector<double>& values) {
    std::vector<Vec3> pos(f.joints.size());
    std::vector<Mat3> rot(f.joints.size());
    for (size_t i = 0; i < f.joints.size(); ++i) {
        const BvhJoint& j = f.joints[i];
        Mat3 local = Mat3::Identity();
        Vec3 translation = j.offset;
        for (size_t c = 0; c < j.channels.size(); ++c) {
            const double v = values.at(j.firstChannel + c);
            const std::string& ch = j.channels[c];
            if (ch == "Xposition") translation.x() = v;
            else if (ch == "Yposition") translation.y() = v;
            else if (ch == "Zposition") translation.z() = v;
            else {
                const Vec3 axis = ch == "Xrotation" ? Vec3::UnitX() : ch == "Yrotation" ? Vec3::UnitY() : Vec3::UnitZ();
                local = local * Eigen::AngleAxisd(v * M_PI / 180, axis).toRotationMatrix();
            }
        }
        if (j.parent < 0) {
            pos[i] = translation;
            rot[i] = local;
        } else {
            pos[i] = pos[j.parent] + rot[j.parent] * translation;
            rot[i] = rot[j.parent] * local;
        }
    }
    return pos;
}

TEST(Bvh, EulerZXYRoundTrip) {
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> ang(-179, 179), pitch(-89, 89);
    for (int i = 0; i < 1000; ++i) {
        const Mat3 r = rotationZXYDeg(ang(rng), pitch(rng), ang(rng));
        const auto e = eulerZXYDeg(r);
        EXPECT_LT((rotationZXYDeg(e[0], e[1], e[2]) - r).norm(), 1e-9);
    }
    const Mat3 lock = rotationZXYDeg(30, 90, 20);  // gimbal lock: the rotation still matches
    const auto e = eulerZXYDeg(lock);
    EXPECT_LT((rotationZXYDeg(e[0], e[1], e[2]) - lock).norm(), 1e-6);
}

// Solve a sequence, write a BVH file, read it back with the parser above and check
// that its own forward kinematics puts every joint where the solver did.
TEST(Bvh, FileReproducesTheSolvedSkeleton) {
    const SkeletonModel m;
    BodySolver::Options o;
    o.smooth = false;
    BodySolver solver(m, o);
    std::mt19937 rng(9);
    std::vector<BodyPose> poses;
    char path[] = "/tmp/stereotrack-bvh-XXXXXX";
    const int fd = mkstemp(path);
    ASSERT_GE(fd, 0);
    ::close(fd);
    BvhOptions bo;
    {
        BvhWriter w;
        ASSERT_EQ(w.open(path, m, bo), 0);
        for (int i = 0; i < 60; ++i) {
            auto s = testing::randomPose(rng, m, i % 2 == 0);
            s.effectors.timestampNs = i * 33'333'333LL;
            BodyPose p;
            ASSERT_TRUE(solver.solve(s.effectors, p));
            poses.push_back(p);
            ASSERT_EQ(w.writeFrame(p), 0);
        }
        ASSERT_EQ(w.close(), 0);
        EXPECT_EQ(w.frames(), 60);
    }
    std::ifstream in(path);
    const BvhFile f = parseBvh(in);
    std::remove(path);
    ASSERT_EQ(f.joints.size(), size_t(kJointCount));
    EXPECT_EQ(f.channelCount, kBvhChannelCount);
    EXPECT_EQ(f.frames, 60);
    EXPECT_NEAR(f.frameTime, 1.0 / 30, 1e-6);
    ASSERT_EQ(f.motion.size(), 60u);
    int endSites = 0;
    for (int j = 0; j < kJointCount; ++j) {
        EXPECT_EQ(f.joints[j].name, jointName(Joint(j)));
        endSites += f.joints[j].hasEndSite;
        if (j > 0) {
            EXPECT_EQ(f.joints[j].parent, index(parentOf(Joint(j))));
        }
    }
    EXPECT_EQ(endSites, 5);
    // Rest pose (all channels zero but the root position): the T-pose, facing +Z.
    std::vector<double> rest(kBvhChannelCount, 0.0);
    const auto tpose = bvhForwardKinematics(f, rest);
    EXPECT_GT(tpose[index(Joint::kHead)].y(), tpose[index(Joint::kNeck)].y());
    EXPECT_GT(tpose[index(Joint::kLeftHand)].x(), 100 * (m.shoulderHalfWidth + m.armReach()) - 1e-3);
    EXPECT_LT(tpose[index(Joint::kLeftFoot)].y(), -100 * m.legReach() + 1e-3);

    const Mat3 cameraToBvh = Vec3(1, -1, -1).asDiagonal();
    double worst = 0;
    for (size_t i = 0; i < poses.size(); ++i) {
        ASSERT_EQ(f.motion[i].size(), size_t(kBvhChannelCount));
        const auto pos = bvhForwardKinematics(f, f.motion[i]);
        for (int j = 0; j < kJointCount; ++j) {
            const Vec3 expected = cameraToBvh * poses[i].joint[j] * bo.unitsPerMetre;
            worst = std::max(worst, (pos[j] - expected).norm());
        }
    }
    EXPECT_LT(worst, 0.01);  // centimetres: the file's 4 decimals
}

TEST(Bvh, OpenFailsWithErrno) {
    BvhWriter w;
    EXPECT_EQ(w.open("/nonexistent-dir/x.bvh", SkeletonModel{}, {}), -ENOENT);
    EXPECT_EQ(w.writeFrame(BodyPose{}), -EBADF);
}

TEST(PoseJson, HoldsEveryJointAndReportsOverflow) {
    const SkeletonModel m;
    std::mt19937 rng(4);
    const auto s = testing::randomPose(rng, m, true);
    BodySolver::Options o;
    o.smooth = false;
    BodySolver solver(m, o);
    BodyPose p;
    ASSERT_TRUE(solver.solve(s.effectors, p));
    p.timestampNs = 1234567890123;
    char buf[2048];
    const int n = formatPoseJson(p, buf, sizeof buf);
    ASSERT_GT(n, 0);
    const std::string js(buf, n);
    EXPECT_EQ(js.rfind("{\"t_ns\":1234567890123,\"connected\":true,\"flags\":0,", 0), 0u) << js;
    EXPECT_EQ(js.back(), '}');
    for (int j = 0; j < kJointCount; ++j) {
        const std::string key = "\"" + std::string(jointName(Joint(j))) + "\":[";
        const size_t at = js.find(key);
        ASSERT_NE(at, std::string::npos) << key;
        double x, y, z;
        ASSERT_EQ(std::sscanf(js.c_str() + at + key.size(), "%lf,%lf,%lf", &x, &y, &z), 3);
        EXPECT_LT((Vec3(x, y, z) - p.joint[j]).norm(), 1e-5);
    }
    EXPECT_EQ(formatPoseJson(p, buf, 100), -ENOSPC);
}

}  // namespace
}  // namespace st::body
