// The descriptor set every compute pass shares (bindings in config.h) and the
// index helper that matches vk::dispatch1D.
#ifndef VKSHADE_BINDINGS_H
#define VKSHADE_BINDINGS_H

#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require

#include "config.h"
#include "types.h"

layout(set = 0, binding = kBindingFrame, std140) uniform Frame { FrameGpu frame; };
layout(set = 0, binding = kBindingPositions, std430) readonly buffer Positions { vec4 positions[]; };
layout(set = 0, binding = kBindingNormals, std430) readonly buffer Normals { vec4 normals[]; };
layout(set = 0, binding = kBindingTriangles, std430) readonly buffer Triangles { uvec4 triangles[]; };
layout(set = 0, binding = kBindingItems, std430) readonly buffer Items { ItemGpu items[]; };
layout(set = 0, binding = kBindingVertexOut, std430) buffer VertexOuts { VertexOut vertexOut[]; };
layout(set = 0, binding = kBindingFaceColor, std430) buffer FaceColors { vec4 faceColor[]; };
layout(set = 0, binding = kBindingVisibility, std430) buffer Visibility { uint64_t visibility[]; };
// The same buffer as 32-bit words (little-endian: word 2i + 1 is pixel i's depth).
layout(set = 0, binding = kBindingVisibility, std430) buffer VisibilityWords { uint visibilityWords[]; };
layout(set = 0, binding = kBindingWork, std430) buffer Work { uvec2 work[]; };
layout(set = 0, binding = kBindingCounters, std430) buffer CounterBlock { Counters counters; };
layout(set = 0, binding = kBindingColor, std430) buffer Colors { vec4 colorOut[]; };
layout(set = 0, binding = kBindingClipList, std430) buffer ClipList { uint clipList[]; };
layout(set = 0, binding = kBindingTileFlags, std430) buffer TileFlags { uint tileFlags[]; };
// The covered tiles of the band (tiles.comp), each as column | row << 16.
layout(set = 0, binding = kBindingTileList, std430) buffer TileList { uint tileList[]; };
layout(set = 0, binding = kBindingFastPhong, std430) buffer FastPhong {
    FastPhongCounts counts;
    uint exact[]; // bit g % 32 of word g / 32: triangle g falls back to exact Phong
} fastPhong;
layout(set = 0, binding = kBindingAccum, std430) buffer Accum { vec4 accum[]; };
layout(set = 0, binding = kBindingLayerKeys, std430) buffer LayerKeys { uint64_t layerKeys[]; };
layout(set = 0, binding = kBindingPrevKeys, std430) buffer PrevKeys { uint64_t prevKeys[]; };
// Transparency's triangle lists: the opaque setup pass appends each range's
// transparent triangles (local indices) at the range's own place of the list
// (global index of its first triangle) and counts them; a peel pass notes
// whether it found a fragment; peelargs.comp turns both into the next peel
// setup's indirect dispatch per range (none once a layer is empty).
layout(set = 0, binding = kBindingTransparentList, std430) buffer TransparentList { uint transparentList[]; };
layout(set = 0, binding = kBindingPeel, std430) buffer PeelState {
    uvec4 found; // x: the current peel pass wrote a fragment
    uint count[]; // per setup range: its transparent triangles
} peelState;
layout(set = 0, binding = kBindingPeelArgs, std430) buffer PeelArgs { uvec4 peelArgs[]; };
layout(set = 0, binding = kBindingHomogeneous, std430) buffer HomogeneousList { uint homogeneousList[]; };
layout(set = 0, binding = kBindingTileItems, std430) buffer TileItems { uint tileItems[]; };
layout(set = 0, binding = kBindingBinRecords, std430) buffer BinRecords { uvec4 binRecords[]; };
// The same buffer as 32-bit words: its last words, from the end, list the
// unbinned items of unclipped triangles (bins.comp's scatter; the raster
// pass with binning takes those only).
layout(set = 0, binding = kBindingBinRecords, std430) buffer BinRecordWords { uint binRecordWords[]; };

layout(set = 0, binding = kBindingPlanes, std430) buffer Planes { vec4 planes[]; };

// The word of binRecordWords that holds entry j of the unbinned items' list.
uint unbinnedItemWord(uint j) {
    return uint(binRecordWords.length()) - 1u - j;
}
#include "lights.h" // specialization constant 4

layout(push_constant) uniform Push {
    uint count;  // invocations this dispatch covers (vk::dispatch1D); shade: the batch's triangles
    uint first;  // setup: first local triangle of the range
    uint stride; // invocations per row of workgroups (vk::Groups1D::stride)
    uint base;   // global index of the batch's local triangle 0 (visibility keys are global)
    uint flags;  // shade: kShadeBackground
    uint bandFirst; // the image band this frame pass works on: its first row
    uint bandRows;  // and its rows (the visibility and colour buffers hold these rows only)
    uint range;     // setup and peel args: the setup range (transparency's per-range lists)
    uint batch;     // setup: triangles per invocation (at most kSetupBatch)
    uint blockGroups; // setup: workgroups a block of its dispatch order (kSetupOrderBlocks)
} push;

// Specialization constant 2: kFrameModelAny, or the shading model of every
// draw item this frame, which folds the other models' code out of the pass
// (lavapipe pays for all the code a shader contains, run or not). The
// kFrameModelAny pipelines are the reference: tests compare the two.
layout(constant_id = 2) const uint kFrameModel = kFrameModelAny;

// Specialization constant 3: false in the setup pass proper, which leaves
// every triangle that needs clipping (against near, far or the guard band)
// to the clip pass, so that it carries none of the clipping code; true in
// the clip pass and in every pass that re-derives a triangle's setup.
layout(constant_id = 3) const bool kClipping = true;

// Specialization constant 8, in the setup, clip and raster passes: every
// triangle (a frame without transparency); the opaque ones only (kt = 0),
// listing the transparent ones (transparentList); or a peel pass over that
// list, which finds each pixel's nearest fragment behind the last layer
// (raster.h's rasterizeRect).
layout(constant_id = 8) const uint kTriangles = kEveryTriangle;

// Specialization constant 9, in the setup pass proper of frames of
// medium-sized triangles: each row of a triangle's bounds is cut to the span
// its edges allow before the walk (raster.h's rasterizeRect).
layout(constant_id = 9) const bool kRowSpans = false;

// Specialization constant 18, in every pass of the fast path's frames of flat
// shading with fewer than kFacetsPerPixelMaxPixelsPerTriangle pixels a
// triangle (the compute backend's facetsPerPixel): flat shading's facet
// colour is evaluated where a pixel shows the facet (shading.h), not for
// every triangle in the setup pass: the same expression (lighting.h's
// facetColor), so the same bits, and in such frames far fewer evaluations.
layout(constant_id = 18) const bool kFacetsPerPixel = false;

// The shading model of a draw item as this pipeline sees it.
uint itemModel(ItemGpu m) {
    return kFrameModel == kFrameModelAny ? m.info.x : kFrameModel;
}

// Whether this pipeline's draw items can have the model: a constant once the
// pipeline is specialized. Code for a model goes under it, since lavapipe
// 22.3 pays for a loop of one model's code even when its trip count folds to
// zero (measured: the constant-shading shade pass at 1080p, 21 ms with the
// other models' loops present, 6.4 ms without).
bool frameMayUse(uint model) {
    return kFrameModel == kFrameModelAny || kFrameModel == model;
}

// (a / n, a % n) for n >= 1, a < 2^31 and a / n < 2^20 (a tile's row, a
// pixel's row: images are at most 65536 pixels high), without integer
// division: x86 has no vector integer division, and llvmpipe divides lane by
// lane (tiles.comp has the cost). The float quotient's relative error is a
// few 2^-24 (Vulkan's 2.5-ulp division included), so it is within one of
// a / n, and one step corrects it: the same results as / and %.
uvec2 quotientRemainder(uint a, uint n) {
    int q = int(float(int(a)) / float(int(n))), r = int(a) - q * int(n);
    q += r < 0 ? -1 : r >= int(n) ? 1 : 0;
    return uvec2(q, int(a) - q * int(n));
}

// The (column, row) of tile t of the band's row-major tiles (frame.size.z across).
uvec2 tileColumnRow(uint t) {
    return quotientRemainder(t, frame.size.z).yx;
}

// The index in tileItems of the tile at image-aligned tile coordinates `tile`
// (a work item's), which reaches into the band (push.bandFirst).
uint tileItemIndex(uvec2 tile) {
    return (tile.y - push.bandFirst / kTileSize) * frame.size.z + tile.x;
}

// The length of each of tileItems' four arrays in this band: its tiles, and
// a row more for a band that starts inside one (the host's buffer has room
// for the tallest band).
uint tileItemCount() {
    return frame.size.z * ((push.bandRows + kTileSize - 1u) / kTileSize + 1u);
}

// The entries binning's list of unbinned items may hold (bins.comp's
// scatter, the args and raster passes after it, whose push.first is the
// record capacity): the records the buffer has room for less the range's
// binned items (Counters::bins.z, the scan's count), which take a record
// each from the front; the list takes a word each from the back.
uint unbinnedCapacity() {
    return push.first - min(counters.bins.z, push.first);
}

// Linear invocation index of a dispatch1D dispatch (groups folded into y).
// The row stride comes from the host: lavapipe (Mesa 22.3) miscomputes
// arithmetic on gl_WorkGroupSize when it is a specialization constant.
uint linearIndex() {
    return gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * push.stride;
}

#endif
