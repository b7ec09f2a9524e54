// The binning passes' code, compiled as bins.comp and, with the shading of
// fresh binned tiles, as bins_fused.comp.
#ifndef VKSHADE_BINS_PASS_H
#define VKSHADE_BINS_PASS_H

// Binned rasterization of a setup range's items of unclipped triangles (the
// fast path's opaque passes, in frames of large triangles): the raster pass
// takes one (triangle, tile) work item per invocation, which walks the item's
// pixels, and where several items meet in a tile they take each depth
// minimum with an atomic (raster.h): on lavapipe a loop over the lanes, each
// a compare-and-swap loop, about half of that pass. Here a tile with several
// items (and at most kMaxBinnedItems) is owned by 16 invocations of one
// workgroup (of kBinnedTilesPerGroup tiles), an invocation per row of it:
// the invocation keeps its row's 16 nearest keys over the tile's items, in
// any order (the minimum of the keys does not depend on it), and writes
// each changed one once. The lanes of a SIMD
// group are rows of one tile and take the same item at the same time. (A
// pixel per invocation measured three times slower: on lavapipe an
// invocation's fixed cost, its texel fetches above all, outweighs a walk.)
// Three passes (constant 12):
// - kBinScan, one workgroup: each binned tile's run of the record list from
//   the items the setup and clip passes counted (tileItems), the list of
//   those tiles with the binned raster pass's indirect dispatch, and their
//   tiles' flags for the shade pass;
// - kBinScatter, one invocation per work item: the triangle's setup (raster.h,
//   the same as the raster pass's) into a record at its tile's cursor;
// - kBinTiles, 16 invocations per listed tile (kBinnedTilesPerGroup tiles a
//   workgroup, one per y): the depth test of the row's pixels against every
//   record of the tile, with the raster pass's edge functions (the same
//   integers) and depth plane (the same expression).
// The raster pass then walks the other items: a tile's only one without
// atomics, those of tiles with more than kMaxBinnedItems and the clip pass's
// with them.
// bins_fused.comp (VKSHADE_FUSED_BINS) compiles the binned raster pass with
// fused.h's shading of a fresh tile, in a module of its own (lavapipe
// compiles every function of a module into each of its pipelines), and the
// scatter that writes each record's colour for it.
#include "texels.h"
#ifdef VKSHADE_FUSED_BINS
#include "fused.h"
#endif
#include "raster.h"

#ifdef VKSHADE_FUSED_BINS
// Whether the fused binned pass shades Gouraud from the triangles' planes
// (fused.h's kPlanes, in a frame of Gouraud alone: the compute backend's
// shadesBinnedTiles), evaluated record by record at each pixel of the row;
// else (constant, flat) each record carries its colour. (A function, not a
// global of the constants: see shade.comp's kPlanes.)
bool gouraudPlanes() {
    return kFusedShading && kPlanes && kFrameModel == kShadingGouraud;
}
#endif

layout(local_size_x_id = 0, local_size_y_id = 1) in;

const uint kBinScan = 0u, kBinScatter = 1u, kBinTiles = 2u;
layout(constant_id = 12) const uint kBinPass = kBinScan;
// Specialization constant 19: the binned raster pass walks a tile's
// front-facing records first and leaves out its back-facing ones in a row
// whose keys are all nearer than theirs (rasterTile; the compute backend's
// skipsBackRecords, for frames of mid-sized triangles). Without it, one walk
// over every record (the readable form, and the faster one for large
// triangles, whose depth bounds are loose and whose tiles have few records).
layout(constant_id = 19) const bool kBackSkip = false;

layout(set = 0, binding = kBindingBinRecordsTexels) uniform usamplerBuffer binRecordsTexels;
layout(set = 0, binding = kBindingTileItemsTexels) uniform usamplerBuffer tileItemsTexels;

// tileItems' four arrays (config.h): counts, first records, cursors, listed tiles.
uint countWord(uint t) { return t; }
uint firstWord(uint t) { return tileItemCount() + t; }
uint cursorWord(uint t) { return 2u * tileItemCount() + t; }
uint listWord(uint i) { return 3u * tileItemCount() + i; }

// The list's flag of a tile whose pixels hold no key yet.
const uint kFreshTile = 0x80000000u;

// Sets the flags of the band's tiles that the image tile of tileItems index
// t reaches (one, or two where the band starts inside a row of tiles).
void flagTile(uint t, uint flag) {
    uvec2 xy = tileColumnRow(t);
    uint y = (xy.y + push.bandFirst / kTileSize) * kTileSize, x = xy.x;
    uint top = max(y, push.bandFirst) - push.bandFirst, bottom = min(y + kTileSize, push.bandFirst + push.bandRows);
    for (uint row = top / kTileSize; row * kTileSize + push.bandFirst < bottom; ++row)
        tileFlags[row * frame.size.z + x] = flag;
}

// The scan: an exclusive prefix sum of the counts, a run of tiles per
// invocation, then across the invocations in shared memory.
const uint kScanSize = 256u; // the host's workgroup size for this pass
shared uint sRecords[kScanSize];
shared uint sTiles[kScanSize];

// Whether a tile with c items this range has them binned: where it has more
// than one (a lone item owns its tile's pixels: the raster pass walks it
// without atomics) and at most kMaxBinnedItems.
bool binnedTile(uint c) {
    return c > 1u && c <= kMaxBinnedItems;
}

uint binnedCount(uint t) {
    uint c = tileItems[countWord(t)];
    return binnedTile(c) ? c : 0u;
}

void scan() {
    uint n = tileItemCount(), lane = gl_LocalInvocationIndex, per = (n + kScanSize - 1u) / kScanSize;
    uint begin = min(lane * per, n), end = min(begin + per, n);
    uint records = 0u, tiles = 0u;
    for (uint t = begin; t < end; ++t) {
        uint c = binnedCount(t);
        records += c;
        tiles += c != 0u ? 1u : 0u;
    }
    sRecords[lane] = records;
    sTiles[lane] = tiles;
    barrier();
    for (uint d = 1u; d < kScanSize; d *= 2u) { // inclusive, Hillis-Steele
        uint r = lane >= d ? sRecords[lane - d] : 0u, k = lane >= d ? sTiles[lane - d] : 0u;
        barrier();
        sRecords[lane] += r;
        sTiles[lane] += k;
        barrier();
    }
    uint record = sRecords[lane] - records, slot = sTiles[lane] - tiles;
    for (uint t = begin; t < end; ++t) {
        uint c = binnedCount(t);
        tileItems[firstWord(t)] = record;
        // The records from the run's start (low 16 bits); with kBackSkip, the back ones from its end.
        tileItems[cursorWord(t)] = 0u;
        if (c != 0u) {
            // The top bit: no pass has written a key into the tile yet (read
            // before its flags are set below; a flag this pass sets for a
            // neighbour in the same tile of the band only makes it read).
            uvec2 tile = tileColumnRow(t) + uvec2(0u, push.bandFirst / kTileSize);
            tileItems[listWord(slot++)] = t | (tileFresh(tile) ? kFreshTile : 0u);
            // Its tiles of the band will hold a triangle, most likely: the
            // shade pass takes them (and writes only the pixels with a key).
            flagTile(t, kTileCovered);
        }
        record += c;
    }
    // A workgroup per kBinnedTilesPerGroup listed tiles, folded into y beyond 65535 across.
    if (lane == kScanSize - 1u) {
        uint listed = sTiles[lane];
        uint groups = (listed + kBinnedTilesPerGroup - 1u) / kBinnedTilesPerGroup, x = min(groups, 65535u);
        counters.bins.x = listed;
        counters.bins.y = 0u; // the scatter's list of unbinned items
        counters.bins.z = sRecords[lane];
        counters.binArgs = uvec4(x, x == 0u ? 1u : (groups + x - 1u) / x, 1u, 0u);
    }
}

// push.first: the record list's capacity (records beyond it are dropped; the
// frame then overflowed the work list, and the host renders it again). An
// item of an unclipped triangle that is not binned goes to the list of those
// (bindings.h's unbinnedItemWord), which the raster pass then takes: that
// pass's pipelines have a fixed cost per invocation, paid by the binned items
// too when it ran over the whole work list (the default scene at 3840x2160
// with every triangle binned: 52,516 items, 9,657 of them unbinned). The
// list fills the words the range's records leave (unbinnedCapacity), so the
// two never meet, not even in a frame that overflows (a failed attempt still
// runs every pass: a record overwritten by list entries would name
// triangles that do not exist).
// A record's texels: the triangle's corners, depth plane and index, then
// (with kBackSkip) its depth bound and (written by bins_fused.comp's
// scatter, read by its binned pass) its colour.
const uint kRecordTexels = 4u;

void scatter() {
    uint i = linearIndex();
    if (i >= min(counters.workCount, frame.counts.w)) return;
    uvec2 item = work[i];
    if ((item.y & kClippedItem) != 0u) return;
    uvec2 tile = uvec2(item.y & 0xffffu, item.y >> 16);
    uint ti = tileItemIndex(tile), count = tileItems[countWord(ti)];
    if (!binnedTile(count)) {
        uint j = atomicAdd(counters.bins.y, 1u);
        if (j < unbinnedCapacity()) binRecordWords[unbinnedItemWord(j)] = i;
        return;
    }
    Setup s;
    if (!setupTriangle(triangleAt(item.x), s)) return; // never: the setup pass made the item
    // The records fill the tile's run from its start. With kBackSkip, the
    // front-facing ones do, and the back-facing ones fill it from its end
    // (kMaxBinnedItems < 2^16: two counts in one word); the slots between
    // are then those of the tile's clipped items, which the count includes
    // and which have no record.
    uint run = tileItems[firstWord(ti)];
    bool fromStart = !kBackSkip || s.front;
    uint old = atomicAdd(tileItems[cursorWord(ti)], fromStart ? 1u : 0x10000u);
    uint r = fromStart ? run + (old & 0xffffu) : run + count - 1u - (old >> 16);
    if (r >= push.first) return;
    binRecords[kRecordTexels * r] = uvec4(s.v[0], s.v[1]);
    binRecords[kRecordTexels * r + 1u] = uvec4(s.v[2], floatBitsToUint(s.depthPlane.xy));
    binRecords[kRecordTexels * r + 2u] =
        uvec4(floatBitsToUint(s.depthPlane.z), floatBitsToUint(s.depthOrigin), push.base + item.x);
    // Texel 3: with kBackSkip, the triangle's depth bound in w (rasterTile);
    // in the fused pass of constant and flat shading, its colour in xyz.
    uvec4 texel3 = uvec4(0u, 0u, 0u, kBackSkip ? floatBitsToUint(depthLowerBound(s)) : 0u);
    bool colored = false;
#ifdef VKSHADE_FUSED_BINS
    // The triangle's colour for the binned pass's fresh tiles: the models
    // taken there (constant, flat) give a triangle one colour at every pixel,
    // so this is the colour the shade pass would give each pixel it wins.
    colored = kFusedShading && !frameMayInterpolate();
    if (colored) {
        TriangleData d = loadTriangle(item.x);
        RowCrossings unused;
        vec3 color, unusedColor;
        bool homogeneous, unusedH; // false: these models do not interpolate
        uint64_t key = uint64_t(push.base + item.x);
        shadeTriangleRow(d, unused, false, key, key, ivec2(0), ivec2(0), color, unusedColor, homogeneous, unusedH);
        texel3.xyz = floatBitsToUint(color);
    }
#endif
    if (colored || kBackSkip) binRecords[kRecordTexels * r + 3u] = texel3;
}

uvec4 recordAt(uint i) {
    return kTexelLoads ? texelFetch(binRecordsTexels, int(i)) : binRecords[i];
}

// A word of tileItems: on lavapipe a storage-buffer load is a loop over the
// lanes, and these are read by every invocation.
uint tileItemsAt(uint word) {
    return kTexelLoads ? texel(tileItemsTexels, word).x : tileItems[word];
}

void rasterTile() {
    uint group =
        (gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x) * kBinnedTilesPerGroup + gl_LocalInvocationID.y;
    if (group >= (kTexelLoads ? texel(countersTexels, kBinsWord).x : counters.bins.x)) return;
    uint listed = tileItemsAt(listWord(group)), t = listed & ~kFreshTile;
    // The run's records [first, frontEnd) (with kBackSkip its front ones,
    // then its back ones [backFirst, backEnd): scatter), none past the
    // list's capacity.
    uint first = tileItemsAt(firstWord(t)), count = tileItemsAt(countWord(t));
    uint cursor = tileItemsAt(cursorWord(t));
    uint frontEnd = min(first + (cursor & 0xffffu), push.first);
    uint backFirst = first + count - (cursor >> 16), backEnd = min(first + count, push.first);
    // The least of the back records' depth bounds (texel 3's w, the scatter's depthLowerBound).
    uint backBound = floatBitsToUint(1.0);
    if (kBackSkip)
        for (uint r = backFirst; r < backEnd; ++r)
            backBound = min(backBound, recordAt(kRecordTexels * r + 3u).w);
    uvec2 tile = tileColumnRow(t) + uvec2(0u, push.bandFirst / kTileSize);
    // This invocation's row of the tile, its pixels in the image and band.
    int y = int(tile.y * kTileSize + gl_LocalInvocationID.x), x0 = int(tile.x * kTileSize);
    bool rowInside = y >= int(push.bandFirst) && y < int(push.bandFirst + push.bandRows);
    int n = rowInside ? min(int(kTileSize), int(frame.size.x) - x0) : 0;
    uint index = rowInside ? uint(y - int(push.bandFirst)) * frame.size.x + uint(x0) : 0u;
    // The keys so far (the setup and clip passes' in-place triangles, the
    // earlier ranges'), kept here over the tile's records; a fresh tile's are all
    // empty. Every loop over them is unrolled, so that each index is a
    // constant and the array lives in registers: one loop with a variable
    // index puts it in memory, which lavapipe reaches lane by lane (binned
    // pass at 16K triangles and 3840x2160, alternated runs: Phong 24 ->
    // 10.6-17 ms, constant with its shading here 23-32 -> 16-22; 1K
    // triangles, Gouraud 12.6-16.4 -> 11.1-11.2). A pixel past the image's
    // right edge (i >= n) is never covered, so never changed.
    uint64_t keys[kTileSize];
    [[unroll]] for (int i = 0; i < int(kTileSize); ++i) keys[i] = ~0ul;
    int reads = (listed & kFreshTile) != 0u ? 0 : n;
    [[unroll]] for (int i = 0; i < int(kTileSize); ++i)
        if (i < reads) keys[i] = keyAt(index + uint(i));
    uint changed = 0u;
#ifdef VKSHADE_FUSED_BINS
    // Each pixel's colour with its key: the winning record's (a fresh tile's
    // colours are stored from these; other tiles' are not used).
    vec3 colors[kTileSize];
    [[unroll]] for (int i = 0; i < int(kTileSize); ++i) colors[i] = vec3(0.0);
    bool planesHold = true; // Gouraud: every record's triangle has its planes (else the tile keeps its keys)
#endif
    int64_t px = int64_t(x0) * kSubpixelOne + kSubpixelOne / 2, py = int64_t(y) * kSubpixelOne + kSubpixelOne / 2;
    float dy = float(y) + 0.5;
    // The front-facing records, then the back-facing ones unless every pixel
    // of the row already holds a key nearer than all of theirs (closed): in a
    // closed mesh's tile the front faces mostly hide the back ones, and a
    // lane that leaves the loop early is skipped (a depth below the bound
    // cannot lose to one at or above it, whatever the triangle indices).
    // (Without kBackSkip, one walk: two walks measured slower there, 1K
    // triangles at 1920x1080, binned pass 6.8 -> 7.5 ms.)
    bool closed = false;
    for (uint segment = 0u; segment < (kBackSkip ? 2u : 1u); ++segment) {
        uint begin = segment == 0u ? first : backFirst, end = segment == 0u ? frontEnd : backEnd;
        for (uint r = begin; r < end && !closed; ++r) {
            uvec4 a = recordAt(kRecordTexels * r), b = recordAt(kRecordTexels * r + 1u),
                  c = recordAt(kRecordTexels * r + 2u);
#ifdef VKSHADE_FUSED_BINS
            // Constant and flat: the record's colour. Gouraud: the triangle's
            // planes (by its global index, the key's), whose value at each
            // pixel is computed below, kept where the record wins: a few
            // products a pixel and record, where the shade pass pays per
            // pixel for reading its key and its triangle's planes again.
            vec3 color = vec3(0.0);
            vec4 p0 = vec4(0.0), p1 = vec4(0.0), p2 = vec4(0.0), p3 = vec4(0.0);
            if (gouraudPlanes()) {
                p0 = planeAt(c.w, 0u);
                p1 = planeAt(c.w, 1u);
                p2 = planeAt(c.w, 2u);
                p3 = planeAt(c.w, 3u);
                planesHold = planesHold && planesHoldFor(p2);
            } else {
                color = uintBitsToFloat(recordAt(kRecordTexels * r + 3u).xyz);
            }
#endif
            ivec2 v0 = ivec2(a.xy), v1 = ivec2(a.zw), v2 = ivec2(b.xy);
            vec4 plane = vec4(uintBitsToFloat(b.zw), uintBitsToFloat(c.x), 0.0);
            vec2 origin = uintBitsToFloat(c.yz);
            int64_t e0 = edgeFunction(v0, v1, px, py), e1 = edgeFunction(v1, v2, px, py),
                    e2 = edgeFunction(v2, v0, px, py);
            int64_t s0 = -(int64_t(v1.y) - int64_t(v0.y)) * kSubpixelOne,
                    s1 = -(int64_t(v2.y) - int64_t(v1.y)) * kSubpixelOne,
                    s2 = -(int64_t(v0.y) - int64_t(v2.y)) * kSubpixelOne;
            // The depth below is the same expression as raster.h's
            // rasterizeRect, the same bits on lavapipe (test_fast_paths'
            // BinnedTilesGiveTheReferenceBits), which fuses no multiply-add.
            // Unrolled, plane.z * (dy - origin.y) is one product for the 16
            // pixels: a driver that fuses multiply-adds where a product has
            // one use could round this pass's depth and the walk's apart
            // (those tests would show it there).
            [[unroll]] for (int i = 0; i < int(kTileSize); ++i) {
                bool covered = e0 >= 0 && e1 >= 0 && e2 >= 0 && i < n;
                e0 += s0;
                e1 += s1;
                e2 += s2;
                float z = plane.x + plane.y * (float(x0 + i) + 0.5 - origin.x) + plane.z * (dy - origin.y);
                z = max(z, 0.0);
                uint64_t k = (uint64_t(floatBitsToUint(z)) << 32) | uint64_t(c.w);
#ifdef VKSHADE_FUSED_BINS
                if (gouraudPlanes()) color = planeIntensity(p0, p1, p2, p3, ivec2(x0 + i, y));
#endif
                if (covered && z < 1.0 && k < keys[i]) {
                    keys[i] = k;
                    changed |= 1u << i;
#ifdef VKSHADE_FUSED_BINS
                    colors[i] = color;
#endif
                }
            }
        }
        // Closed: the back records cannot change this row.
        closed = kBackSkip;
        [[unroll]] for (int i = 0; i < int(kTileSize); ++i)
            closed = closed && (i >= n || uint(keys[i] >> 32) < backBound);
    }
#ifdef VKSHADE_FUSED_BINS
    // A fresh tile whose items are all among its records (none of a clipped
    // triangle's, which the clipping raster pass walks later, and none
    // dropped) has its final keys: its pixels' colours, as the shade pass
    // would give them, instead of the keys; its flag tells the shade pass to
    // leave it. (The frame's passes after this one read no keys.)
    // (The host takes this pass for constant and flat shading, which need no
    // homogeneous interpolation, and for Gouraud from the planes, which
    // needs none where they hold: a tile with a record whose triangle has
    // none, which the homogeneous pass takes, keeps its keys.)
    bool shaded = kFusedShading && (!frameMayInterpolate() || (gouraudPlanes() && planesHold)) &&
                  (listed & kFreshTile) != 0u && (cursor & 0xffffu) + (cursor >> 16) == count &&
                  first + count <= push.first;
    for (uint once = shaded ? 1u : 0u; once > 0u; --once) {
        // The winning records' colours (the scatter's, the same expression
        // the shade pass evaluates, or Gouraud's planePixelValue: one load a
        // record, not three a pixel:
        // 1K triangles, constant shading, frame minima in three sets of
        // alternated runs, 1920x1080 9.3-12.0 -> 7.8-9.2 ms, 3840x2160
        // 32-36 -> 24-34; flat about even).
        [[unroll]] for (int i = 0; i < int(kTileSize); ++i)
            if (((changed >> i) & 1u) != 0u) colorOut[index + uint(i)] = vec4(colors[i], 1.0);
        if (gl_LocalInvocationID.x == 0u) flagTile(t, kTileShaded); // the other rows' stores are this pass's too
    }
    if (shaded) return;
#endif
    [[unroll]] for (int i = 0; i < int(kTileSize); ++i)
        if ((changed & (1u << i)) != 0u) visibility[index + uint(i)] = keys[i];
}

void main() {
    if (kBinPass == kBinScan) scan();
    if (kBinPass == kBinScatter) scatter();
    if (kBinPass == kBinTiles) rasterTile();
}

#endif
