// Constants read by both the C++ host and the GLSL passes, each with its reason.
#ifndef VKSHADE_CONFIG_H
#define VKSHADE_CONFIG_H

#ifdef __cplusplus
#include <cstdint>
#define VKSHADE_CONST(type, name, value) inline constexpr type name = value
namespace vkshade::gpu {
using uint = std::uint32_t;
#else
#define VKSHADE_CONST(type, name, value) const type name = value
#endif

// Window coordinates snap to 1/256 pixel (8 fractional bits), as Vulkan
// implementations do (lavapipe reports subPixelPrecisionBits = 8).
VKSHADE_CONST(int, kSubpixelBits, 8);
VKSHADE_CONST(int, kSubpixelOne, 256);

// Window coordinates are clipped to +-2^20 pixels around the image centre (a
// guard band far outside any image): snapped coordinates then fit in 29 bits
// and edge-function products in int64.
VKSHADE_CONST(float, kGuardBandPixels, 1048576.0);

// A clipped triangle has at most 3 + 6 vertices (near, far and four guard planes).
VKSHADE_CONST(int, kMaxPolygon, 9);

// Large triangles are rasterized as (triangle, tile) work items of 16x16
// pixels, so a full-screen triangle spreads over many invocations; triangles
// whose bounding box holds at most kSmallTrianglePixels pixels are rasterized
// by their setup invocation directly (in frames that bin, only those of at
// most kBinningInPlacePixels: kBinMinPixelsPerTriangle).
VKSHADE_CONST(uint, kTileSize, 16u);
// A work item's tile is x | y << 16 (at most 4096 tiles a side); this bit
// marks the items of a triangle that needed clipping, which the raster pass
// with clipping takes (the one without clipping code takes the others).
VKSHADE_CONST(uint, kClippedItem, 0x80000000u);
// 1024 rather than 256: at 16K triangles and 1920x1080 (bounds of 300-1000
// pixels) setup + raster took 41.6 ms with 256 and 26 ms with 1024 (2048: 28),
// the same at 256K and 1M. An invocation's 16 triangles then walk at most
// 16K pixels, well inside lavapipe's ~65K loop iterations an invocation.
VKSHADE_CONST(uint, kSmallTrianglePixels, 1024u);
// The setup pass cuts each row to the triangle's span (kRowSpans) in frames
// that do not bin (kBinMinPixelsPerTriangle) with at least this many pixels
// per triangle (the compute backend's
// rowSpans). 4 rather than 16 since the spans are tight (raster.h's
// kSpanSlack): 256K triangles at 1920x1080 (8 pixels each), setup pass
// 25.9-32.5 -> 21.9-26.2 ms; at 2 pixels a triangle (1M at 1920x1080) no
// gain (55.4-58.4 -> 51.8-59.5), a row there holding a pixel or two. (No
// sweep point lies between 2 and 8 pixels a triangle: 4 is the middle.)
VKSHADE_CONST(uint, kRowSpanMinPixelsPerTriangle, 4u);
// The shade pass takes two pixels per invocation (kShadeCoveredPairs) in
// frames with at least this many pixels per triangle (the compute backend's
// shadesPairs): Gouraud shading's (in every frame that takes it from the
// planes, kPlaneMinPixelsPerTriangle), and constant and flat shading's,
// whose second trip for a pair split between two triangles reads one colour.
VKSHADE_CONST(uint, kPairMinPixelsPerTriangle, 64u);
VKSHADE_CONST(uint, kPairMinPixelsPerTriangleUnlit, 16u);
// The shade pass evaluates Gouraud's and Phong's planes (planes.comp) in
// frames with at least this many pixels per triangle (the compute backend's
// usesPlanes). The planes pass costs 15-45 ns a triangle on lavapipe (256K
// triangles: 3.9 ms; 16K: 0.25-0.7), the planes save the shade pass about
// 2-3 ns a covered pixel (16K triangles, Gouraud: 10.7 -> 7.4 ms at
// 1920x1080, 38 -> 27 at 3840x2160): at 16 pixels a triangle (16K at
// 512x512, the scenes at 512x512) the two were even in alternated runs, at
// 32 (256K triangles at 3840x2160) the frame gained (Gouraud's shade pass
// 45 -> 38 ms for the planes' 3.9).
VKSHADE_CONST(uint, kPlaneMinPixelsPerTriangle, 24u);
// Flat shading's facet colours are evaluated in the shade pass, where a
// pixel shows the facet, in frames with fewer than this many pixels per
// triangle (the compute backend's facetsPerPixel, bindings.h's
// kFacetsPerPixel), and in the setup pass for every triangle otherwise: the
// lighting model costs the setup pass about 12 ns a triangle at 4M
// triangles, the shade pass 3-6 ns a covered pixel. Measured on lavapipe
// (three alternated rounds, frame medians), see the README.
VKSHADE_CONST(uint, kFacetsPerPixelMaxPixelsPerTriangle, 4u);
// Binning (bins.comp) in frames with at least this many pixels per triangle
// (the compute backend's binning()): every triangle but the tiniest
// (kBinningInPlacePixels) is cut into work items (setup.comp's kBinning),
// and the
// items of a tile with several go to a workgroup that owns the tile, with
// no atomics. Measured on lavapipe against binning only the items of
// triangles beyond kSmallTrianglePixels from 512 pixels a triangle (compute
// frame medians, three alternated runs): the sweep's sphere at 16K
// triangles and 3840x2160 47/46/58/80 -> 31/29/43/65 ms (constant / flat /
// Gouraud / Phong), at 1920x1080 13/13/16/22 -> 12/10/14/19, 1K triangles
// 0.58-1.03 of the time; teapot.json at 3840x2160 0.69-0.85, default.json
// there 0.75-0.96 but at 1920x1080 1.08-1.28 (constant and flat: the binned
// pass 3.5 ms against the raster and shade passes' 2.7), 72 points in all:
// geomean 0.94. Below 32 it loses: 16K triangles at 512x512 (16 pixels
// each) 1.23-1.31, 256K at 1920x1080 (8 each) 1.42-1.90, and 256K at
// 3840x2160 (31.8 each: binning from 24) 1.1-1.3 (its items need two setup
// ranges, and so the shade pass: no fused shading). (An earlier 0.68-1.04
// there had lost the shade pass's timestamps, 338169b.)
VKSHADE_CONST(uint, kBinMinPixelsPerTriangle, 32u);
// In frames that bin, a triangle whose bounds hold at most this many pixels
// is still drawn by its setup invocation: a mesh far from the camera in a
// frame of few pixels a triangle on average (the teapot at three times its
// distance, 1920x1080: 4 pixels a triangle on screen, 130 over the frame)
// made records of a pixel or two, each costing the binned pass 16 rows of
// 16 pixels. Measured (six alternated runs, second-lowest frame medians):
// that teapot at 1920x1080 constant / Phong 0.77 / 0.78 of binning every
// triangle, at 3840x2160 0.98 / 0.94; 37 points of the sphere, both scenes
// and that teapot: geomean 0.96, the others within the noise (0.85-1.16).
VKSHADE_CONST(uint, kBinningInPlacePixels, 16u);
// A tile with more items than this keeps the raster pass's atomics: one
// binned invocation walks 16 pixels per item, and lavapipe 22.3 stops an
// invocation's loops after about 65K iterations in all. (Below 2^16: the
// scatter keeps a tile's front and back record counts in one word.)
VKSHADE_CONST(uint, kMaxBinnedItems, 2048u);
// Listed tiles one workgroup of the binned raster pass takes (an invocation
// per row of each, 16 x this many): on lavapipe each workgroup has a fixed
// cost of its own. Measured with LP_NUM_THREADS=1 (one worker thread, whose
// times repeat within a few per cent; see the README's benchmark notes),
// three alternated rounds, binned pass medians, 1 -> 4 tiles: 1K triangles
// at 512x512 constant 1.85 -> 1.75 ms, Gouraud 2.20 -> 2.08; at 1920x1080
// 6.81 -> 6.52 and 7.80 -> 7.33; 16K at 1920x1080 12.31 -> 11.69 and
// 8.37 -> 7.82; at 3840x2160 1K constant 25.9 -> 23.7, 16K Gouraud 41.5 ->
// 40.1, Phong 20.4 -> 19.5. Eight tiles measured the same as four.
VKSHADE_CONST(uint, kBinnedTilesPerGroup, 4u);
// The binned raster pass walks a tile's front-facing records first and
// leaves the back-facing ones out of the rows whose keys are all nearer than
// a lower bound of their depths (bins_pass.h's kBackSkip) in frames of at
// most this many pixels a triangle. Measured with LP_NUM_THREADS=1, three
// alternated rounds, binned-pass medians, without -> with: 1K triangles at
// 512x512 (273 pixels each) constant 1.83 -> 1.73 ms, Gouraud 2.16 -> 2.00;
// 16K at 1920x1080 (129) constant 12.3 -> 9.8, Gouraud 8.1 -> 6.2, Phong
// 8.1 -> 6.2; at 3840x2160 (514) constant 33.1 -> 31.0, Gouraud 40.3 ->
// 36.7. With it in every binning frame: 1K triangles at 3840x2160 (8,640)
// constant 23.9 -> 26.7, Gouraud 27.4 -> 29.3, and at 1920x1080 (2,160)
// Phong 3.6 -> 3.9: a large triangle's depth bound is loose, and its tiles
// have few records.
VKSHADE_CONST(uint, kBackSkipMaxPixelsPerTriangle, 1024u);
// The binned pass shades Gouraud's fresh tiles from the planes (the compute
// backend's shadesBinnedTiles) in frames with at least this many pixels per
// triangle: it evaluates every record's planes at each pixel of the row,
// where the shade pass evaluates the winner's alone, so it pays per record.
// Measured on lavapipe (alternated runs, frame medians / minima): at 128
// pixels a triangle it loses (16K triangles at 1920x1080 17.3 / 13.8 ->
// 19.3 / 14.7 ms, default.json there 11.3 / 9.5 -> 12.0 / 10.1; 64K at
// 3840x2160 even, 67.5 / 57.8 -> 64.2 / 58.0); from about 500 it gains
// (16K at 3840x2160 42.0 -> 37.5, 4K at 1920x1080 14.3 / 12.3 -> 9.7 /
// 9.4, 1K at 1920x1080 8.9 -> 7.5, 1K at 512x512, 273 each, 2.87 -> 2.70).
VKSHADE_CONST(uint, kBinnedGouraudMinPixelsPerTriangle, 256u);

// Triangles one setup invocation handles in turn (amortises its fixed cost),
// at most; fewer when that would leave fewer than kSetupMinGroups workgroups
// (lavapipe runs a workgroup on one thread).
VKSHADE_CONST(uint, kSetupBatch, 16u);
VKSHADE_CONST(uint, kSetupMinGroups, 32u);
// The setup pass's workgroups take the range's triangles in this many blocks,
// in bit-reversed order (setup.comp): lavapipe hands each of its worker
// threads a contiguous run of a dispatch's workgroups, and a mesh's pixels are
// not spread evenly over its triangles (the benchmark's sphere is rings from
// pole to pole, and the equator's cover most of the pixels). 256K triangles
// at 3840x2160 take two setup ranges, each half of the sphere: one worker
// walked most of each range's pixels (the pass took 77-80 ms on one thread,
// 53-58 on two). In blocks, three alternated rounds on two threads, setup
// pass medians: there 53.3-58.5 -> 41.1-44.8 ms over the four models (frames
// 76-105 -> 63-94), 1M triangles at 1920x1080 (two ranges) 37.0-38.2 ->
// 31.7-32.6; on one thread the same as before (README). A power of two, so that each
// half, quarter, ... of the dispatch takes every second, fourth, ... block.
// The second half's blocks are moved by half the range, so that the two
// workers, which run the two halves side by side, walk blocks apart, not
// neighbours that share rows of the visibility buffer (4M triangles, four
// alternated rounds: the setup pass at 3840x2160 190 -> 175 ms, at 1920x1080
// 89.7 -> 86.5). The dispatch is padded to whole blocks (workgroups beyond the
// range take nothing).
VKSHADE_CONST(uint, kSetupOrderBlocks, 16u);

// Shade pass flag: this dispatch also writes the background of uncovered pixels
// (the first batch's; every batch shades the pixels its own triangles won).
VKSHADE_CONST(uint, kShadeBackground, 1u);

// Workgroup sizes (specialization constants 0 and 1 of every pass).
VKSHADE_CONST(uint, kGroupSize1D, 64u);
VKSHADE_CONST(uint, kGroupSize2D, 8u);

// Shading models and interpolation modes as the passes see them.
VKSHADE_CONST(uint, kShadingConstant, 0u);
VKSHADE_CONST(uint, kShadingFlat, 1u);
VKSHADE_CONST(uint, kShadingGouraud, 2u);
VKSHADE_CONST(uint, kShadingPhong, 3u);
// The debug views (debug.h), shading models of the same pipelines: the
// interpolated unit normal as a colour, the depth, a colour per triangle.
VKSHADE_CONST(uint, kShadingNormals, 4u);
VKSHADE_CONST(uint, kShadingDepth, 5u);
VKSHADE_CONST(uint, kShadingTriangles, 6u);
// Bishop and Weimer's fast Phong shading (fastphong.h).
VKSHADE_CONST(uint, kShadingPhongFast, 7u);
VKSHADE_CONST(uint, kShadingModels, 8u);
// The compute passes' specialization constant 2 (bindings.h): the one model of
// every draw item this frame, or any model (each item's own, read per item).
VKSHADE_CONST(uint, kFrameModelAny, 8u);
// Fast Phong falls back to exact Phong for a triangle over which the unit
// normal, or the direction to the eye or to a point or spot light, turns by
// more than this angle between two corners: cos(kFastPhongMaxSpreadDeg).
VKSHADE_CONST(float, kFastPhongMaxSpreadDeg, 15.0);
VKSHADE_CONST(float, kFastPhongMinCos, 0.96592583);
VKSHADE_CONST(uint, kInterpolationScreen, 0u);
VKSHADE_CONST(uint, kInterpolationPerspective, 1u);
// A shade pipeline that reads the mode from the frame (the reference passes).
VKSHADE_CONST(uint, kEitherInterpolation, 2u);
VKSHADE_CONST(uint, kCullNone, 0u);
VKSHADE_CONST(uint, kCullBack, 1u);
VKSHADE_CONST(uint, kSpecularPhong, 0u); // max(R.V, 0)^n
VKSHADE_CONST(uint, kSpecularBlinn, 1u); // max(N.H, 0)^n, H = normalise(L + V)
// The lighting features a frame uses (specialization constant 5, lights.h):
// pipelines leave out the code of those it does not.
VKSHADE_CONST(uint, kLightingSpot, 1u);     // a spot light
VKSHADE_CONST(uint, kLightingBlinn, 2u);    // a Blinn material
VKSHADE_CONST(uint, kLightingTwoSided, 4u); // two-sided lighting
VKSHADE_CONST(uint, kLightingAll, 7u);

// Descriptor bindings of set 0, shared by every compute pass.
VKSHADE_CONST(uint, kBindingFrame, 0u);      // uniform FrameGpu
VKSHADE_CONST(uint, kBindingPositions, 1u);  // vec4 per vertex: world xyz, w = draw item (uint bits)
VKSHADE_CONST(uint, kBindingNormals, 2u);    // vec4 per vertex: world unit normal
VKSHADE_CONST(uint, kBindingTriangles, 3u);  // uvec4 per triangle: i0, i1, i2, draw item
VKSHADE_CONST(uint, kBindingItems, 4u);      // ItemGpu per draw item
VKSHADE_CONST(uint, kBindingLights, 5u);     // LightGpu per light
VKSHADE_CONST(uint, kBindingVertexOut, 6u);  // VertexOut per vertex
VKSHADE_CONST(uint, kBindingFaceColor, 7u);  // vec4 per triangle (flat shading)
VKSHADE_CONST(uint, kBindingVisibility, 8u); // uint64 per pixel: depth bits << 32 | triangle
VKSHADE_CONST(uint, kBindingWork, 9u);       // uvec2 per work item: triangle, tile
VKSHADE_CONST(uint, kBindingCounters, 10u);  // Counters
VKSHADE_CONST(uint, kBindingColor, 11u);     // vec4 per pixel: linear RGB
VKSHADE_CONST(uint, kBindingClipList, 12u);  // uint per triangle of a setup range: those that need clipping
// The first kMaxUniformLights lights again, as a uniform array (lights.h):
// lavapipe reads a uniform at a uniform offset once for all lanes, a storage
// buffer lane by lane. 256 lights of 64 bytes are exactly the 16 KiB
// maxUniformBufferRange every Vulkan device has (types.h asserts it); a scene with more lights
// uses pipelines that read binding 5 instead.
VKSHADE_CONST(uint, kBindingUniformLights, 13u);
VKSHADE_CONST(uint, kMaxUniformLights, 256u);
// Frames with 1 to kMaxUnrolledLights lights get passes specialized to their
// count (lights.h's kLightCount).
VKSHADE_CONST(uint, kMaxUnrolledLights, 4u);
VKSHADE_CONST(uint, kBindingTileFlags, 14u); // uint per 16x16 tile of the band: kTile* below (0: empty so far)
// A tile's flag: some triangle covers a pixel (its key is in the visibility
// buffer), or the raster pass shaded the tile's pixels itself (raster_pass.h's
// kFusedShading: no keys, no shade pass).
VKSHADE_CONST(uint, kTileCovered, 1u);
VKSHADE_CONST(uint, kTileShaded, 2u);
VKSHADE_CONST(uint, kBindingTileList, 15u);  // uint per tile: the covered tiles' indices
// Fast Phong (fastphong.comp): phong-fast triangles and fallbacks counted,
// then one bit per triangle of the geometry (global index): exact Phong.
VKSHADE_CONST(uint, kBindingFastPhong, 16u);
// Transparency by depth peeling (docs/scene-format.md, "Transparency"), per
// pixel of the band: the layers composited so far (xyz: colour C, w: 1 - T
// for the transmittance T left), this layer's visibility key, the last one's.
VKSHADE_CONST(uint, kBindingAccum, 17u);
VKSHADE_CONST(uint, kBindingLayerKeys, 18u);
VKSHADE_CONST(uint, kBindingPrevKeys, 19u);
VKSHADE_CONST(uint, kBindingTransparentList, 20u); // uint per triangle: each range's transparent ones
VKSHADE_CONST(uint, kBindingPeel, 21u);            // uvec4 found, then uint per setup range
VKSHADE_CONST(uint, kBindingPeelArgs, 22u);        // VkDispatchIndirectCommand (uvec4) per setup range
// The shade pass over covered tiles leaves the pixels that need the
// homogeneous interpolation (a corner at or behind the eye, or no scanline
// crossing) to a pass of their own: uint per pixel of the band, its index.
VKSHADE_CONST(uint, kBindingHomogeneous, 23u);
// Uniform texel buffer views of buffers above, read where a pass's
// specialization constant 11 says so (texels.h, lights.h): on lavapipe a
// texel fetch is one vector gather, a storage-buffer load a loop over the
// lanes. The lights' view comes first: the raster backend's draws read their
// lights through it, and its layout stops after it.
VKSHADE_CONST(uint, kBindingLightsTexels, 24u);     // RGBA32UI over binding 5: a LightGpu's four vec4s
VKSHADE_CONST(uint, kBindingVisibilityTexels, 25u); // RG32UI over binding 8: one key
VKSHADE_CONST(uint, kBindingTrianglesTexels, 26u);  // RGBA32UI over binding 3: one triangle
VKSHADE_CONST(uint, kBindingItemsTexels, 27u);      // RGBA32UI over binding 4: an item's four vec4s
VKSHADE_CONST(uint, kBindingVertexOutTexels, 28u);  // RGBA32UI over binding 6: a VertexOut's three
VKSHADE_CONST(uint, kBindingNormalsTexels, 29u);    // RGBA32UI over binding 2
VKSHADE_CONST(uint, kBindingPositionsTexels, 30u);  // RGBA32UI over binding 1
VKSHADE_CONST(uint, kBindingFaceColorTexels, 31u);  // RGBA32UI over binding 7
VKSHADE_CONST(uint, kBindingTileListTexels, 32u);   // R32UI over binding 15: one covered tile
VKSHADE_CONST(uint, kBindingCountersTexels, 33u);   // R32UI over binding 10: Counters' words
VKSHADE_CONST(uint, kTileCountWord, 3u);            // Counters::tileCount's word (types.h checks it)
// Per 16x16 tile of the image that reaches into the band (image-aligned
// rows of tiles, from the one holding the band's first row), four arrays of
// n = tileItemCount() words (bindings.h): the work items the setup and clip
// passes appended for it this setup range; then, for binning (bins.comp),
// its first bin record, the cursor past its last, and the list of tiles with
// items. The fast path's raster pass takes an item that is its tile's only
// one without atomics.
VKSHADE_CONST(uint, kBindingTileItems, 34u);
// Binning (bins.comp): per binned work item of an unclipped triangle, its
// tile's run of the list, three uvec4 (the snapped corners, the depth plane,
// the key's triangle); from the buffer's end, a word per unbinned one (its
// index in the work list); and the same buffer as an RGBA32UI texel view.
VKSHADE_CONST(uint, kBindingBinRecords, 35u);
VKSHADE_CONST(uint, kBindingBinRecordsTexels, 36u);
VKSHADE_CONST(uint, kBindingTileItemsTexels, 37u); // R32UI over binding 34
VKSHADE_CONST(uint, kBinsWord, 24u);               // Counters::bins.x's word (types.h checks it)
// Per triangle of a batch, in frames whose shade pass evaluates planes
// (planes.comp, shading.h's kPlanes): kPlaneTexels vec4s (shading.h's
// loadTriangle says which holds what); and the same as an RGBA32UI view.
VKSHADE_CONST(uint, kBindingPlanes, 38u);
VKSHADE_CONST(uint, kBindingPlanesTexels, 39u);
VKSHADE_CONST(uint, kPlaneTexels, 7u);
VKSHADE_CONST(uint, kBindingCount, 40u);
// Transparent surfaces composited in front of the opaque one, nearest first;
// those beyond are left out.
VKSHADE_CONST(uint, kMaxTransparentLayers, 8u);
// Which triangles the setup, clip and raster passes take (their
// specialization constant 8, bindings.h).
VKSHADE_CONST(uint, kEveryTriangle, 0u);
VKSHADE_CONST(uint, kOpaqueTriangles, 1u);
VKSHADE_CONST(uint, kPeelTriangles, 2u);
// Peel pass flag: the first layer (there is no previous one to peel past).
VKSHADE_CONST(uint, kFirstLayer, 2u);
// Args pass flag: it runs after the setup pass, before the clip pass, whose
// work items therefore start at the count so far (Counters::clippedFirst).
VKSHADE_CONST(uint, kArgsAfterSetup, 4u);
// Args pass flag: it runs after binning's scatter (bins.comp), and the raster
// pass without clipping is dispatched over the unbinned items it listed.
VKSHADE_CONST(uint, kArgsAfterBins, 8u);
// The raster backend's set has the same numbering up to kBindingLightsTexels;
// it leaves 6, 8-10, 12, 14, 15 and 20-23 unused (bound to a placeholder), its
// binding 7 holds the flat stream (draw.h) and 11 the composite's output.

// The shade pass's modes (specialization constant 6): every pixel of the
// band (the reference), or the covered pixels of the covered tiles, the band
// filled with the background by a copy before (the fast path).
VKSHADE_CONST(uint, kShadeEveryPixel, 0u);
VKSHADE_CONST(uint, kShadeCoveredTiles, 2u);
// Transparency: shade the pixels of a peeled layer into the accumulation
// (every pixel of the band; composite.comp then puts it over the colour).
VKSHADE_CONST(uint, kShadeLayer, 3u);
// The fast path's layer pass: only the tiles the peel pass flagged.
VKSHADE_CONST(uint, kShadeLayerTiles, 5u);
// After a layer: its keys become the previous layer's and are emptied, over
// every pixel, or over the tiles the peel flagged.
VKSHADE_CONST(uint, kShadeMoveKeys, 6u);
VKSHADE_CONST(uint, kShadeMoveKeysTiles, 7u);
// The pixels the covered-tile pass listed for the homogeneous interpolation
// (one invocation each, an indirect dispatch).
VKSHADE_CONST(uint, kShadeHomogeneous, 8u);
// The covered-tile pass with two pixels of a row per invocation, for frames
// of large triangles (shade.comp's kPair).
VKSHADE_CONST(uint, kShadeCoveredPairs, 9u);

#ifdef __cplusplus
} // namespace vkshade::gpu
#endif
#undef VKSHADE_CONST

#endif
