#version 460
#extension GL_GOOGLE_include_directive : require
// Shade pass, one invocation per pixel (or per pair of pixels), over every
// pixel of the band or over the covered tiles: the visibility buffer names
// the winning triangle, and shading.h gives its colour there.
#include "texels.h"

layout(local_size_x_id = 0, local_size_y_id = 1) in;

// Specialization constant 6: which pixels this pipeline shades (kShade*).
layout(constant_id = 6) const uint kShadeMode = kShadeEveryPixel;
// Specialization constant 7: the wireframe overlay (debug.h) over every model.
layout(constant_id = 7) const bool kWireframe = false;
// Specialization constant 12: the frame's interpolation mode (kInterpolation*)
// in the fast path, or kEitherInterpolation, read from the frame (the
// reference). lavapipe runs both sides of a branch: in a pass that reads
// the mode, screen interpolation pays for perspective's divisions too.
layout(constant_id = 12) const uint kShadeInterpolation = kEitherInterpolation;

// Specialization constant 14: Gouraud and Phong from the triangle's planes
// (planes.comp; shading.h's kPlanes), set only for a covered-tile pass
// (kDeferHomogeneous) of one of those models without the overlay (the
// compute backend's usesPlanes). (A constant, not an expression of the
// others: glslang 11 evaluates such a global's && at its first use, in one
// function, and the SPIR-V fails validation.)
layout(constant_id = 14) const bool kPlanes = false;

// The covered-tile pass has no homogeneous interpolation code (lavapipe
// would pay for it at every pixel: Gouraud's shade pass at 1920x1080 took
// 14.3 ms with it, 12.5 without); it lists the pixels that need it
// for the kShadeHomogeneous pass, which has it.
const bool kDeferHomogeneous = kShadeMode == kShadeCoveredTiles || kShadeMode == kShadeCoveredPairs;

// The covered-tile pass of a frame of large triangles shades two neighbouring
// pixels of a row per invocation (kShadeCoveredPairs): a triangle's data is
// read once for both when they show the same triangle, as they then mostly
// do; on lavapipe each read is a loop over the SIMD lanes and costs more than
// the arithmetic. Each pixel's colour comes from the same operations as with
// one pixel. Where neighbours mostly show different triangles, a pair costs
// two trips of twice the arithmetic, and the host keeps one pixel per
// invocation; so it does for Phong, whose lighting is the larger cost.
const bool kPair = kShadeMode == kShadeCoveredPairs;

#include "shading.h"

void main() {
    // Rows of the image band (push.bandFirst, push.bandRows); its buffers start at its first row.
    // Every pixel: a 2D dispatch over the band. Covered
    // tiles: one workgroup per tile of the tile list (an indirect dispatch
    // folded into y beyond push.stride / kGroupSize1D groups across), 16x16
    // invocations, or 8x16 of two pixels each (kPair).
    uvec2 local = gl_GlobalInvocationID.xy;
    const bool layer = kShadeMode == kShadeLayer || kShadeMode == kShadeLayerTiles;
    if (kShadeMode == kShadeCoveredTiles || kShadeMode == kShadeCoveredPairs || kShadeMode == kShadeLayerTiles ||
        kShadeMode == kShadeMoveKeysTiles) {
        uint group = gl_WorkGroupID.x + gl_WorkGroupID.y * (push.stride / kGroupSize1D);
        if (group >= tileCount()) return;
        uint tile = tileAt(group);
        uvec2 within = kPair ? gl_LocalInvocationID.xy * uvec2(2, 1) : gl_LocalInvocationID.xy;
        local = uvec2(tile & 0xffffu, tile >> 16) * kTileSize + within;
    }
    if (kShadeMode == kShadeHomogeneous) { // a pixel the covered-tile pass listed
        uint i = linearIndex();
        if (i >= counters.homogeneous.x) return;
        uint listed = homogeneousList[i];
        local = quotientRemainder(listed, frame.size.x).yx;
    }
    ivec2 pixel = ivec2(local) + ivec2(0, int(push.bandFirst));
    if (pixel.x >= int(frame.size.x) || local.y >= push.bandRows) return;
    uint index = local.y * frame.size.x + uint(pixel.x);
    if (kShadeMode == kShadeMoveKeys || kShadeMode == kShadeMoveKeysTiles) { // the next layer peels past this one
        prevKeys[index] = layerKeys[index];
        layerKeys[index] = ~uint64_t(0);
        return;
    }
    // A layer pass shades the transparent surface its peel pass found; the
    // second pixel of a pair is the next one of the row, if the row has it.
    ivec2 pixel1 = pixel + ivec2(1, 0);
    bool second = kPair && pixel1.x < int(frame.size.x);
    uint64_t key0 = layer ? layerKeys[index] : keyAt(index), key1 = ~uint64_t(0);
    if (kPair) key1 = keyAt(second ? index + 1u : index);
    // One dispatch per batch: it shades the pixels its triangles won (and, for
    // the first batch, the uncovered ones); the other pixels belong to others.
    uint t0 = uint(key0 & 0xffffffffUL) - push.base, t1 = uint(key1 & 0xffffffffUL) - push.base;
    bool background = (push.flags & kShadeBackground) != 0u;
    bool write0 = key0 == ~uint64_t(0) ? background : t0 < push.count;
    bool write1 = second && (key1 == ~uint64_t(0) ? background : t1 < push.count);
    if (!write0 && !write1) return;
    vec3 color0 = frame.background.xyz, color1 = color0;
    float kt = 0.0;
    bool h0 = false, h1 = false;
    if (!kPair && write0 && key0 != ~uint64_t(0)) {
        TriangleData d = loadTriangle(t0);
        vec3 c1;
        bool g1;
        shadeTriangle(d, key0, key1, pixel, pixel1, color0, c1, h0, g1);
        kt = d.m.kd.w;
    }
    // A pair: the triangle of pixel 0 if it is to be shaded, else pixel 1's,
    // else the batch's first (and its key, so that every read stays in range;
    // the colours are dropped), for both pixels, with no control flow around
    // it: lavapipe pays for masking the code inside a loop or an if, even where
    // every lane runs it (the full-screen triangle at 1920x1080, constant
    // shading's shade pass: 11.5 ms in a loop over the pair's triangles, 9.8
    // without; Gouraud's 21.7 and 19.5).
    bool shade0 = write0 && key0 != ~uint64_t(0), shade1 = write1 && key1 != ~uint64_t(0);
    if (kPair) {
        uint tA = shade0 ? t0 : shade1 ? t1 : 0u;
        uint64_t kA = shade0 ? key0 : shade1 ? key1 : uint64_t(push.base), kB = shade1 ? key1 : kA;
        TriangleData d = loadTriangle(tA);
        vec3 cA, cB;
        bool gA, gB;
        shadeTriangle(d, kA, kB, shade0 ? pixel : pixel1, pixel1, cA, cB, gA, gB);
        color0 = shade0 ? cA : color0;
        h0 = shade0 && gA;
        color1 = shade1 && t1 == tA ? (shade0 ? cB : cA) : color1;
        h1 = shade1 && t1 == tA && (shade0 ? gB : gA);
        // A pair split between two triangles: the second pixel's, in one more trip.
        for (uint once = shade0 && shade1 && t1 != t0 ? 1u : 0u; once > 0u; --once) {
            TriangleData e = loadTriangle(t1);
            shadeTriangle(e, key1, key1, pixel1, pixel1, cA, cB, gA, gB);
            color1 = cA;
            h1 = gA;
        }
    }
    if (kDeferHomogeneous) { // left to the homogeneous pass
        if (h0) homogeneousList[atomicAdd(counters.homogeneous.x, 1u)] = index;
        if (kPair && h1) homogeneousList[atomicAdd(counters.homogeneous.x, 1u)] = index + 1u;
    }
    if (layer) { // front to back: C += T (1 - kt) I, T *= kt
        vec4 a = accum[index];
        float T = 1.0 - a.w;
        accum[index] = vec4(a.xyz + T * (1.0 - kt) * color0, 1.0 - T * kt);
        return;
    }
    if (write0 && !h0) colorOut[index] = vec4(color0, 1.0);
    if (kPair && write1 && !h1) colorOut[index + 1u] = vec4(color1, 1.0);
}
