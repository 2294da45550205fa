#pragma once

#include "body/skeleton.h"

namespace st::body {

// Analytic two-bone inverse kinematics (shoulder-elbow-hand, hip-knee-foot).
// The middle joint lies in the plane spanned by root->target and the pole direction,
// on the pole's side; its flexion is limited to [0, maxFlexion].
struct TwoBoneProblem {
    Vec3 root;            // shoulder or hip
    Vec3 target;          // measured hand or foot
    double upper = 0;     // root -> middle joint
    double lower = 0;     // middle joint -> end
    Vec3 pole;            // direction the middle joint should bend towards (any length)
    Vec3 fallbackPole;    // used when `pole` is (nearly) parallel to root->target
    double maxFlexionDeg = 150;
    double tolerance = 0.04;  // fraction of upper+lower before a clamp is flagged
};

struct TwoBoneSolution {
    Vec3 middle;        // elbow or knee
    Vec3 end;           // reproduced hand or foot (== target when reachable)
    Vec3 bendDir;       // unit, perpendicular to root->target, towards the middle joint
    Vec3 hingeAxis;     // unit, (root->target) x bendDir: the flexion axis
    double flexionDeg = 0;  // 0 = straight
    double residual = 0;    // |end - target|, metres
    bool unreachable = false;   // target beyond reach by more than the tolerance
    bool flexionLimit = false;  // target closer than the flexion limit allows, beyond tolerance
    bool degenerate = false;    // target at the root: direction undefined, kept previous
};

TwoBoneSolution solveTwoBone(const TwoBoneProblem& p);

}  // namespace st::body
