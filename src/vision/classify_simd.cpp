// Placeholder dispatch until the Highway kernels land: the scalar reference.
#include "vision/classify_kernels.h"

namespace st::kernels {

void classifyRowSimd(const CompiledClass* classes, int count, const RowInput& in,
                     RowOutput out) {
    classifyRowScalar(classes, count, in, out);
}

const char* simdTargetName() { return "scalar"; }

}  // namespace st::kernels
