#version 460
#extension GL_GOOGLE_include_directive : require
// Facet pass of the raster backend, one invocation per triangle of a flat
// draw item's range: flat shading's one colour per facet, the lighting model
// at the facet's world centroid with its normal normalise(cross(p1 - p0,
// p2 - p0)) -- lighting.h's facetColor, as in the compute path's setup (or
// shade) pass, so both get the same colour. It writes the flat draw's
// vertex stream: corner k of local triangle t is vertex 3t + k, two vec4
// (position, colour) at faceColor[6t + 2k] and [6t + 2k + 1], so a
// non-indexed draw carries the colour as a vertex attribute and the
// fragment shader reads no buffer.
#include "bindings.h"
#include "lighting.h"

layout(local_size_x_id = 0) in;

void main() {
    uint i = linearIndex();
    if (i >= push.count) return;
    uint t = push.first + i;
    uvec4 tri = triangles[t];
    vec3 p0 = positions[tri.x].xyz, p1 = positions[tri.y].xyz, p2 = positions[tri.z].xyz;
    vec4 color = vec4(facetColor(p0, p1, p2, items[tri.w]), 1.0);
    faceColor[6u * t + 0u] = vec4(p0, 1.0);
    faceColor[6u * t + 1u] = color;
    faceColor[6u * t + 2u] = vec4(p1, 1.0);
    faceColor[6u * t + 3u] = color;
    faceColor[6u * t + 4u] = vec4(p2, 1.0);
    faceColor[6u * t + 5u] = color;
}
