#include "render/truth_io.h"

#include <algorithm>
#include <cstdio>
#include <ostream>

namespace st::render {
namespace {

std::string number(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    std::string s = buf;
    // FileStorage needs a decimal point or exponent to read a matrix element as real.
    if (s.find_first_of(".eEn") == std::string::npos) s += ".";
    return s;
}

void writeMatrix(std::ostream& out, const char* key, int rows, int cols, const double* data) {
    out << key << ": !!opencv-matrix\n   rows: " << rows << "\n   cols: " << cols
        << "\n   dt: d\n   data: [ ";
    for (int i = 0; i < rows * cols; ++i) out << (i ? ", " : "") << number(data[i]);
    out << " ]\n";
}

void writeCamera(std::ostream& out, const char* kKey, const char* dKey, const CameraIntrinsics& c) {
    const double K[9] = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
    writeMatrix(out, kKey, 3, 3, K);
    // Five coefficients (k1 k2 p1 p2 k3) unless the rational terms are used, as OpenCV does.
    const bool rational = c.dist[5] != 0 || c.dist[6] != 0 || c.dist[7] != 0;
    writeMatrix(out, dKey, 1, rational ? 8 : 5, c.dist.data());
}

std::string touchNames(const Scenario& s, uint32_t mask) {
    std::string names;
    for (size_t j = 0; j < s.scene.objects.size(); ++j)
        if (mask & (1u << j)) names += (names.empty() ? "" : "|") + s.scene.objects[j].name;
    return names;
}

}  // namespace

std::string_view roleName(Role role) {
    switch (role) {
        case Role::kTarget: return "target";
        case Role::kDistractor: return "distractor";
        case Role::kProp: return "prop";
    }
    return "?";
}

void writeCalibrationYaml(std::ostream& out, const StereoRig& rig) {
    out << "%YAML:1.0\n---\n";
    writeCamera(out, "K1", "D1", rig.left);
    writeCamera(out, "K2", "D2", rig.right);
    writeMatrix(out, "R", 3, 3, rig.leftToRight.R.data());
    writeMatrix(out, "T", 3, 1, rig.leftToRight.T.data());
    out << "image_width: " << rig.left.width << "\nimage_height: " << rig.left.height << "\n";
}

void writeTruthCsvHeader(std::ostream& out) {
    out << "frame,time,object,role,class,x,y,z";
    for (const char* cam : {"left", "right"})
        out << ',' << cam << "_u," << cam << "_v," << cam << "_in_image," << cam << "_silhouette_px,"
            << cam << "_visible_px," << cam << "_touches," << cam << "_own_px," << cam << "_own_u," << cam << "_own_v";
    out << '\n';
}

void writeTruthCsvRows(std::ostream& out, const Scenario& s, const FrameTruth& t) {
    char buf[256];
    for (size_t i = 0; i < t.objects.size(); ++i) {
        const SceneObject& o = s.scene.objects[i];
        const ObjectTruth& ot = t.objects[i];
        std::snprintf(buf, sizeof buf, "%d,%.6f,%s,%s,%s,%.9f,%.9f,%.9f", t.frame, t.time, o.name.c_str(),
                      std::string(roleName(o.role)).c_str(), o.colourClass.c_str(), ot.centre.x(),
                      ot.centre.y(), ot.centre.z());
        out << buf;
        for (const CameraTruth& c : ot.camera) {
            std::snprintf(buf, sizeof buf, ",%.6f,%.6f,%d,%d,%d,", c.u, c.v, c.inImage ? 1 : 0,
                          c.silhouettePx, c.visiblePx);
            out << buf << touchNames(s, c.touches);
            std::snprintf(buf, sizeof buf, ",%d,%.6f,%.6f", c.ownPx, c.ownU, c.ownV);
            out << buf;
        }
        out << '\n';
    }
}

void writeObjectsCsv(std::ostream& out, const Scenario& s, const FrameTruth& first) {
    out << "name,role,class,shape,size_x,size_y,size_z,albedo_r,albedo_g,albedo_b,rgb_r,rgb_g,rgb_b,"
           "click_u,click_v,click_visible\n";
    const Lighting& light = s.scene.lighting;
    for (size_t i = 0; i < s.scene.objects.size(); ++i) {
        const SceneObject& o = s.scene.objects[i];
        const bool sphere = o.shape.kind == ShapeKind::kSphere;
        const double sx = sphere ? o.shape.radius : o.shape.halfSize.x();
        const double sy = sphere ? o.shape.radius : o.shape.halfSize.y();
        const double sz = sphere ? o.shape.radius : o.shape.halfSize.z();
        // Colour of a surface facing the camera (normal -z) under full light.
        const double shade = light.ambient + light.diffuse * std::max(0.0, -light.towardsLight.z());
        const CameraTruth& c = first.objects[i].camera[0];
        char buf[512];
        std::snprintf(buf, sizeof buf, "%s,%s,%s,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%d,%.3f,%.3f,%d\n",
                      o.name.c_str(), std::string(roleName(o.role)).c_str(), o.colourClass.c_str(),
                      sphere ? "sphere" : "box", sx, sy, sz, o.albedo[0], o.albedo[1], o.albedo[2],
                      int(std::min(255.0, o.albedo[0] * shade * 255 + 0.5)),
                      int(std::min(255.0, o.albedo[1] * shade * 255 + 0.5)),
                      int(std::min(255.0, o.albedo[2] * shade * 255 + 0.5)), c.u, c.v,
                      c.visiblePx > 0 ? 1 : 0);
        out << buf;
    }
}

}  // namespace st::render
