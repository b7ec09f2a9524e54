// The raster pass's code, compiled as raster.comp and, with the fused
// shading of lone tiles, as raster_fused.comp.
#ifndef VKSHADE_RASTER_PASS_H
#define VKSHADE_RASTER_PASS_H

// Raster pass, one invocation per (triangle, tile) work item: the triangle's
// covered pixels inside the tile go through the depth test. Work items name
// the batch's local triangle. It runs twice: specialized without clipping
// over the list, for the items of unclipped triangles, then with it over the
// items the clip pass made, which follow the setup pass's (args.comp). (On
// lavapipe an invocation that returns at once still pays for the clipping
// code's local arrays: over every item, with none to clip, that pass took
// 2.8 ms of the full-screen triangle's frame at 1920x1080 and 3.8 ms of 1K
// triangles'.)
#include "texels.h"

layout(local_size_x_id = 0) in;

// Specialization constant 12, in the fast path's opaque raster passes: a
// work item that is its tile's only one this band (tileItems; the setup and
// clip passes count them) owns the tile's pixels in this dispatch, the
// setup pass's in-place triangles and the earlier ranges having finished
// before it, so it takes each pixel's minimum with a plain read and write
// (raster.h's rasterizeRect). On lavapipe an atomic is a loop over the
// lanes, each a compare-and-swap loop: the full-screen triangle's raster
// pass at 1920x1080 took 12.8 ms with atomics, 6.7 with plain stores.
layout(constant_id = 12) const bool kExclusiveTiles = false;
// Specialization constant 14, with binning (bins.comp): the items of
// unclipped triangles in tiles with more than one item this setup range were
// binned, and the binned raster pass has taken them; this pass takes the
// others, from the scatter pass's list.
layout(constant_id = 14) const bool kBinnedTiles = false;
// raster_fused.comp (VKSHADE_FUSED_SHADING) compiles this pass with the
// shading code below in a module of its own: lavapipe compiles every
// function a module holds into each of its pipelines, and the other raster
// pipelines carried it for nothing (a render of the default scene took
// 4.4-5.0 s with the code apart, 6.8-8.2 with it in raster.comp).
#ifdef VKSHADE_FUSED_SHADING
// With fused.h's kFusedShading, a lone item in a fresh tile, whose pixels no
// other triangle of the frame reaches, shades them itself (the full-screen
// triangle at 1920x1080, constant shading: raster + shade 14.3 -> 7.9 ms).
#include "fused.h"

// The lone item's triangle, loaded once for all its pixels.
TriangleData gFused;

// The lone item's edge crossings of scanline y (shading.h's first half),
// once for the row's pixels, where the model interpolates.
RowCrossings fusedRow(int y) {
    RowCrossings row;
    if (frameMayInterpolate() && !kPlanes) row = rowCrossings(gFused, float(y) + 0.5);
    return row;
}

// The colour the shade pass would give the pixel of visibility key `key`
// (homogeneous: it needs the homogeneous pass instead).
vec3 fusedColor(RowCrossings row, uint64_t key, ivec2 pixel, out bool homogeneous) {
    vec3 color, unused;
    bool unusedH;
    shadeTriangleRow(gFused, row, true, key, key, pixel, pixel, color, unused, homogeneous, unusedH);
    return color;
}

#else
const bool kFusedShading = false;
#endif

#include "raster.h"

void main() {
    // With clipping, over the clip pass's items only: they follow the setup pass's.
    uint i = linearIndex() + (kClipping ? counters.clippedFirst : 0u);
    // With binning, over the items bins.comp's scatter left unbinned.
    if (kBinnedTiles && !kClipping) {
        if (i >= min(counters.bins.y, unbinnedCapacity())) return;
        i = binRecordWords[unbinnedItemWord(i)];
    }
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
    uvec2 tile = uvec2(item.y & 0xffffu, (item.y & ~kClippedItem) >> 16);
    ivec2 corner = ivec2(tile * kTileSize);
    ivec4 rect = ivec4(max(s.bounds.xy, corner), min(s.bounds.zw, corner + int(kTileSize) - 1));
    uint items = kExclusiveTiles ? tileItems[tileItemIndex(tile)] : 0u;
    bool exclusive = kExclusiveTiles && kTriangles != kPeelTriangles && items == 1u;
    // A lone item whose tile no pass has written to yet stores its keys without reading.
    bool fresh = exclusive && tileFresh(tile);
    // Each walk in a loop of its own, which lavapipe skips when no lane takes it.
    for (uint once = fresh ? 1u : 0u; once > 0u; --once) {
#ifdef VKSHADE_FUSED_SHADING
        if (kFusedShading && !kClipping) gFused = loadTriangle(item.x);
#endif
        // A shaded walk that met a pixel needing the homogeneous
        // interpolation (rare) walks again storing keys, and its tile goes
        // to the shade pass after all.
        bool again = rasterizeRect(s, push.base + item.x, rect, true, true, true);
        for (uint redo = again ? 1u : 0u; redo > 0u; --redo)
            rasterizeRect(s, push.base + item.x, rect, true, true, false);
    }
    for (uint once = exclusive && !fresh ? 1u : 0u; once > 0u; --once)
        rasterizeRect(s, push.base + item.x, rect, true, false, false);
    for (uint once = exclusive ? 0u : 1u; once > 0u; --once)
        rasterizeRect(s, push.base + item.x, rect, false, false, false);
}

#endif
