#version 460
#extension GL_GOOGLE_include_directive : require
// Turns the number of work items into the raster pass's indirect dispatch,
// folding workgroups into y beyond the device's x limit (push.count).
#include "bindings.h"

layout(local_size_x = 1) in;

void main() {
    uint items = min(counters.workCount, frame.counts.w);
    uint groups = (items + kGroupSize1D - 1u) / kGroupSize1D;
    uint x = min(groups, push.count);
    uint y = x == 0u ? 1u : (groups + x - 1u) / x;
    counters.rasterGroups = groups;
    counters.rasterArgs = uvec4(x, y, 1u, 0u);
}
