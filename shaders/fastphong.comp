#version 460
#extension GL_GOOGLE_include_directive : require
// Fast Phong's triangle pass, one invocation per triangle of a batch, in
// both backends before anything is drawn: counts the phong-fast triangles
// and sets the bit of each one that falls back to exact Phong (fastphong.h).
// The host clears the buffer first.
#include "bindings.h"
#include "lighting.h"
#include "fastphong.h"

layout(local_size_x_id = 0) in;

void main() {
    uint i = linearIndex();
    if (i >= push.count) return;
    uint t = push.first + i;
    uvec4 tri = triangles[t];
    if (items[tri.w].info.x != kShadingPhongFast) return;
    atomicAdd(fastPhong.counts.triangles, 1u);
    if (!fastPhongFallback(positions[tri.x].xyz, positions[tri.y].xyz, positions[tri.z].xyz, normals[tri.x].xyz,
                           normals[tri.y].xyz, normals[tri.z].xyz))
        return;
    atomicAdd(fastPhong.counts.fallbacks, 1u);
    uint g = push.base + t;
    atomicOr(fastPhong.exact[g / 32u], 1u << (g % 32u));
}
