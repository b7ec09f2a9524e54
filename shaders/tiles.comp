#version 460
#extension GL_GOOGLE_include_directive : require
// Tile pass, one invocation per 16x16 tile of the band (push.count of them):
// the tiles whose flag the setup, bins or raster pass set to kTileCovered (a
// triangle covers one of their pixels) go to the tile list, over which the
// shade pass runs the lighting; the band was filled with the background
// before, and the raster pass shaded the kTileShaded ones.
#include "bindings.h"

layout(local_size_x_id = 0) in;

void main() {
    uint i = linearIndex();
    if (i >= push.count) return;
    // Its column and row, divided out once here rather than at each of the
    // shade pass's invocations: there lavapipe divides lane by lane, a tenth
    // of the pass at 1K triangles, 512x512 (LP_NUM_THREADS=1, Phong's shade
    // pass 4.73 -> 4.42 ms; 4.47 with quotientRemainder at each invocation).
    uvec2 tile = tileColumnRow(i);
    if (tileFlags[i] == kTileCovered) tileList[atomicAdd(counters.tileCount, 1u)] = tile.x | (tile.y << 16);
}
