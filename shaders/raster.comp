#version 460
#extension GL_GOOGLE_include_directive : require
// Raster pass, one invocation per (triangle, tile) work item: the triangle's
// covered pixels inside the tile go through the depth test. Work items name
// the batch's local triangle. It runs twice over the list: specialized
// without clipping for the items of unclipped triangles, then with it for the
// items the clip pass made.
#include "texels.h"
#include "raster.h"

layout(local_size_x_id = 0) in;

void main() {
    uint i = linearIndex();
    if (i >= min(counters.workCount, frame.counts.w)) return;
    // The host leaves this pass's texel loads off (constant 11): it reads once
    // per work item, and the views measured no faster here.
    uvec2 item = work[i];
    // Two pipelines share the list: with clipping (kClipping), the items of
    // triangles that needed it; without, all others (bindings.h).
    if (((item.y & kClippedItem) != 0u) != kClipping) return;
    uvec4 tri = triangleAt(item.x);
    Setup s;
    if (!setupTriangle(tri, s)) return;
    ivec2 tile = ivec2(item.y & 0xffffu, (item.y & ~kClippedItem) >> 16) * int(kTileSize);
    ivec4 rect = ivec4(max(s.bounds.xy, tile), min(s.bounds.zw, tile + int(kTileSize) - 1));
    rasterizeRect(s, push.base + item.x, rect);
}
