// The shade pass's code in the passes that resolve a tile's pixels in full
// and may shade them at once (raster_fused.comp's lone items, bins_fused.comp's
// binned tiles): in the fast path's frames of one shading model that nothing
// reads keys from after the shade pass (one setup range and band, no
// transparency or wireframe; the compute backend's fusesShading). Such a pass
// stores the colours of a fresh tile's pixels, with shading.h's code, instead
// of their keys for the shade pass to read back, and flags the tile
// kTileShaded, which leaves it out of the shade pass. On lavapipe a pixel's
// key store and fetch cost about what its constant shading does.
#ifndef VKSHADE_FUSED_H
#define VKSHADE_FUSED_H

// Specialization constant 15: this pipeline shades the tiles it can.
layout(constant_id = 15) const bool kFusedShading = false;
// Specialization constant 16, with kFusedShading: the shade pass's constant
// 12, the frame's interpolation mode.
layout(constant_id = 16) const uint kShadeInterpolation = kEitherInterpolation;
// The rest of shading.h's constants: one pixel per invocation, no overlay,
// and no homogeneous interpolation: shading.h reports a pixel that needs it
// (a scanline that misses the edges through its centre, by rounding: no
// corner is behind the eye in these passes), and the pass leaves its tile
// to the shade pass (raster_pass.h). The homogeneous code in the walk, in a
// loop no lane entered, measured a quarter of the full-screen triangle's
// raster pass with Gouraud shading (1920x1080: 15.7-16.4 -> 11.0-11.7 ms
// without it; Phong 37.0-41.2 -> 31.4-36.1); a branch in the walk that
// listed the pixel for the homogeneous pass instead cost as much.
const bool kDeferHomogeneous = true, kPair = false, kWireframe = false;
// Specialization constant 17: shading.h's kPlanes, as the frame's shade pass
// (the compute backend's usesPlanes), so that a tile gives the same bits
// whichever pass shades it.
layout(constant_id = 17) const bool kPlanes = false;

#include "shading.h"

#endif
