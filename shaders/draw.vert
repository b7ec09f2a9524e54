#version 460
#extension GL_GOOGLE_include_directive : require
// Vertex stage of the raster backend: non-indexed, three vertices per
// triangle, pulled from the geometry buffers (triangle gl_VertexIndex / 3,
// corner gl_VertexIndex % 3). Gouraud items get the lighting model at the
// vertex with its normal and position; Phong items pass both on.
#include "draw.h"
#include "lighting.h"

layout(location = 0) out vec4 outA;
layout(location = 1) out vec3 outB;
layout(location = 2) flat out uvec2 outIds;

void main() {
    uint t = uint(gl_VertexIndex) / 3u;
    uint corner = uint(gl_VertexIndex) % 3u;
    uvec4 tri = triangles[t];
    uint v = tri[corner];
    vec3 P = positions[v].xyz;
    ItemGpu m = items[tri.w];
    vec4 clip = frame.viewProj * vec4(P, 1.0);

    vec3 a = vec3(0.0), b = vec3(0.0);
    if (m.info.x == kShadingGouraud) {
        a = lightingModel(P, normals[v].xyz, m);
    } else if (m.info.x == kShadingPhong) {
        a = normals[v].xyz;
        b = P;
    }
    if (frame.options.x == kInterpolationScreen) {
        outA = vec4(a * clip.w, clip.w);
        outB = b * clip.w;
    } else {
        outA = vec4(a, 1.0);
        outB = b;
    }
    outIds = uvec2(t, tri.w);
    gl_Position = clip;
}
