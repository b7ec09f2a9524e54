#version 460
#extension GL_GOOGLE_include_directive : require
// Transparency: one invocation per setup range (push.count of them) turns
// the range's count of transparent triangles into the indirect dispatch of
// the next peel pass's setup, or none when the last peel pass found no
// fragment (every later layer would be empty too). Workgroups fold into y
// beyond push.stride / kGroupSize1D across, as args.comp does.
#include "bindings.h"

layout(local_size_x = 1) in;

void main() {
    uint r = gl_GlobalInvocationID.x;
    if (r >= push.count) return;
    uint invocations = peelState.found.x != 0u ? peelState.count[r] : 0u;
    uint groups = (invocations + kGroupSize1D - 1u) / kGroupSize1D;
    uint across = push.stride / kGroupSize1D;
    uint x = min(groups, across);
    peelArgs[r] = uvec4(x, x == 0u ? 1u : (groups + x - 1u) / x, 1u, 0u);
}
