#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace st::testing {

// Real GigE Vision cameras without hardware: Aravis's arv-fake-gv-camera-0.8 (a real
// GVCP/GVSP device) in network namespaces of the test's own making, one per camera,
// each joined to the test's namespace by a veth pair.
//
// Nothing outlives the test, even if it crashes: the test process first moves itself
// into a fresh network namespace (enterPrivateNetwork) so it touches no interface of
// the machine; each camera namespace belongs to a holder process, and holders and
// cameras die with the test (PR_SET_PDEATHSIG), taking their namespaces and the veth
// pairs with them. No `ip netns add` mount is left behind to clean up.
class FakeGigeRig {
public:
    // Must run before any thread exists (a network namespace is per thread): at the
    // top of main(). Returns false (with the reason) if not permitted (not root) or
    // the tools are missing; the caller then skips.
    static bool enterPrivateNetwork(std::string& why);

    FakeGigeRig() = default;
    ~FakeGigeRig();
    FakeGigeRig(const FakeGigeRig&) = delete;
    FakeGigeRig& operator=(const FakeGigeRig&) = delete;

    // Adds camera `index` (0..200) as 10.77.<index>.2, reached from 10.77.<index>.1,
    // on a veth pair with the given MTU; starts its fake camera. Returns its address.
    std::string addCamera(int index, const std::string& serial, int lostPacketsPerThousand,
                          int mtu = 9000);
    void killCamera(int index);     // SIGKILL, like pulling the cable's far end
    void restartCamera(int index);  // same namespace, address and serial
    std::string localAddress(int index) const;

private:
    struct Camera {
        int index = 0;
        std::string serial;
        int lostPerThousand = 0;
        pid_t holder = -1;
        pid_t fake = -1;
    };
    void startFake(Camera& c);
    Camera& find(int index);
    std::vector<Camera> cameras_;
};

}  // namespace st::testing
