#version 460
#extension GL_GOOGLE_include_directive : require
// Setup pass, push.batch triangles per invocation: cull, snap and bound it
// (a triangle that needs clipping goes to the clip list, and the same code
// with clipping runs over that list as the clip pass);
// evaluate flat shading once at the facet's centroid (unless
// kFacetsPerPixel: the shade pass does); rasterize a small triangle right
// here, or cut a large one's bounds into 16x16 tiles and append one work
// item per tile for the raster pass.
#include "texels.h"
#include "lighting.h"
#include "raster.h"

layout(local_size_x_id = 0) in;

// Specialization constant 12, in the setup pass proper of frames that bin
// (the compute backend's binning()): only a triangle whose bounds hold at
// most kBinningInPlacePixels pixels is drawn here, every other one is cut
// into work items for binning. The clip pass still draws its small
// triangles (kSmallTrianglePixels) in place.
layout(constant_id = 12) const bool kBinning = false;

// t is local to the batch; visibility keys carry the global push.base + t.
void setupOne(uint t) {
    uvec4 tri = triangleAt(t);
    // Transparency: the opaque pass lists the transparent triangles for the peel passes.
    if (kTriangles == kOpaqueTriangles && !kClipping && itemAt(tri.w).kd.w > 0.0) {
        transparentList[push.base + push.first + atomicAdd(peelState.count[push.range], 1u)] = t;
        return;
    }
    Setup s;
    if (!setupTriangle(tri, s)) {
        if (gNeedsClipping) clipList[atomicAdd(counters.clipCount, 1u)] = t; // at most once per triangle
        return;
    }

    if ((kFrameModel == kFrameModelAny || kFrameModel == kShadingFlat) && !kFacetsPerPixel) {
        ItemGpu m = itemAt(tri.w);
        if (itemModel(m) == kShadingFlat)
            faceColor[t] = vec4(facetColor(positionAt(tri.x).xyz, positionAt(tri.y).xyz, positionAt(tri.z).xyz, m), 1.0);
    }

    uvec2 extent = uvec2(s.bounds.zw - s.bounds.xy) + 1u;
    if (extent.x * extent.y <= (kBinning ? kBinningInPlacePixels : kSmallTrianglePixels)) {
        rasterizeRect(s, push.base + t, s.bounds, false, false, false);
        return;
    }
    // The tiles of the bounds that the triangle reaches (about half of a
    // large triangle's bounds are outside it): one item each. The count may
    // exceed the list's capacity; the host then refits and renders again.
    uvec2 tile0 = uvec2(s.bounds.xy) / kTileSize, tile1 = uvec2(s.bounds.zw) / kTileSize;
    uint across = tile1.x - tile0.x + 1u;
    uint count = across * (tile1.y - tile0.y + 1u);
    uint capacity = frame.counts.w;
    for (uint k = 0u; k < count; ++k) {
        uvec2 tile = tile0 + quotientRemainder(k, across).yx;
        ivec2 corner = ivec2(tile * kTileSize);
        if (!rectMayCover(s, ivec4(max(s.bounds.xy, corner), min(s.bounds.zw, corner + int(kTileSize) - 1)))) continue;
        uint slot = atomicAdd(counters.workCount, 1u);
        // Counted beyond the capacity too: only an item that is its tile's
        // only one may skip the atomics (raster.comp), and a frame that
        // overflows is rendered again after the refit anyway.
        if (kTriangles != kPeelTriangles) atomicAdd(tileItems[tileItemIndex(tile)], 1u);
        if (slot < capacity) work[slot] = uvec2(t, tile.x | (tile.y << 16) | (kClipping ? kClippedItem : 0u));
    }
}

// The setup pass: several triangles per invocation, since lavapipe pays a
// fixed cost per invocation (it initialises the polygon arrays), spread over
// kSetupBatch triangles. The clip pass (kClipping): one triangle of the clip
// list per invocation, an indirect dispatch sized by the args pass.
void main() {
    if (kClipping) {
        uint i = linearIndex();
        if (i < counters.clipCount) setupOne(clipList[i]);
        return;
    }
    if (kTriangles == kPeelTriangles) { // the range's transparent triangles (an indirect dispatch)
        uint i = linearIndex();
        if (i < peelState.count[push.range]) setupOne(transparentList[push.base + push.first + i]);
        return;
    }
    // Each workgroup takes a run of consecutive triangles, the chunk of its
    // index in a dispatch order of kSetupOrderBlocks blocks of
    // push.blockGroups workgroups: bit-reversed, so that the dispatch's
    // first half takes the even blocks, its second half the odd ones, each
    // quarter every fourth block, and so on; and the second half's blocks
    // moved by half the range (still the odd ones), so that the two halves,
    // run side by side, walk blocks apart (config.h). A permutation of the
    // padded dispatch's workgroups.
    uint group = gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x;
    uint chunk = group;
    if (group < kSetupOrderBlocks * push.blockGroups) {
        uvec2 block = quotientRemainder(group, push.blockGroups);
        uint reversed = bitfieldReverse(block.x) >> (32 - findLSB(kSetupOrderBlocks));
        uint shifted = (reversed + (block.x & (kSetupOrderBlocks / 2u))) % kSetupOrderBlocks;
        chunk = shifted * push.blockGroups + block.y;
    }
    uint groupSize = push.stride / gl_NumWorkGroups.x; // not gl_WorkGroupSize: see the README's platform notes
    uint first = (chunk * groupSize + gl_LocalInvocationID.x) * push.batch;
    for (uint k = 0u; k < push.batch && first + k < push.count; ++k) setupOne(push.first + first + k);
}
