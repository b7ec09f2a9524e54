#version 460
#extension GL_GOOGLE_include_directive : require
// Turns the number of work items into the raster pass's indirect dispatch,
// and the clip list's length into the clip pass's, folding workgroups into y
// beyond the device's x limit (push.count); both passes take their row
// stride from push.count * kGroupSize1D. The clip pass appends its items
// after the setup pass's: run after the setup pass (kArgsAfterSetup), it
// notes where they will start, and the raster pass with clipping is
// dispatched over those items only. Run after binning's scatter
// (kArgsAfterBins, push.first the record capacity), the raster pass without
// clipping is dispatched over the items it left unbinned.
#include "bindings.h"

layout(local_size_x = 1) in;

uvec4 dispatchFor(uint invocations) {
    uint groups = (invocations + kGroupSize1D - 1u) / kGroupSize1D;
    uint x = min(groups, push.count);
    uint y = x == 0u ? 1u : (groups + x - 1u) / x;
    return uvec4(x, y, 1u, 0u);
}

void main() {
    uint items = min(counters.workCount, frame.counts.w);
    if ((push.flags & kArgsAfterSetup) != 0u) counters.clippedFirst = counters.workCount;
    bool afterBins = (push.flags & kArgsAfterBins) != 0u;
    counters.rasterArgs = dispatchFor(afterBins ? min(counters.bins.y, unbinnedCapacity()) : items);
    counters.clippedArgs = dispatchFor(items - min(counters.clippedFirst, items));
    counters.clipArgs = dispatchFor(counters.clipCount);
    // A 16x16 workgroup per covered tile (shade.comp).
    counters.shadeArgs = dispatchFor(counters.tileCount * kGroupSize1D);
    counters.homogeneousArgs = dispatchFor(counters.homogeneous.x);
}
