#version 460
#extension GL_GOOGLE_include_directive : require
// Facet pass of the raster backend, one invocation per triangle: flat
// shading's one colour per facet, the lighting model at the facet's world
// centroid with its normal normalise(cross(p1 - p0, p2 - p0)) -- the same
// expression as the compute path's setup pass, so both get the same colour.
#include "bindings.h"
#include "lighting.h"

layout(local_size_x_id = 0) in;

void main() {
    uint t = linearIndex();
    if (t >= push.count) return;
    uvec4 tri = triangles[t];
    ItemGpu m = items[tri.w];
    if (m.info.x != kShadingFlat) return;
    vec3 p0 = positions[tri.x].xyz, p1 = positions[tri.y].xyz, p2 = positions[tri.z].xyz;
    vec3 N = facetNormal(p0, p1, p2);
    faceColor[t] = vec4(lightingModel((p0 + p1 + p2) / 3.0, N, m), 1.0);
}
