#version 460
#extension GL_GOOGLE_include_directive : require
// Vertex pass: world -> clip space for every vertex and, for Gouraud items,
// the lighting model at the vertex with its normal and position.
#include "texels.h"
#include "lighting.h"
#include "raster.h"

layout(local_size_x_id = 0) in;

void main() {
    uint i = linearIndex();
    if (i >= push.count) return;
    vec4 p = positionAt(i);
    // The colour only where an item may be Gouraud-shaded (only its shade pass reads it).
    if (frameMayUse(kShadingGouraud)) {
        vec3 color = vec3(0.0);
        ItemGpu m = itemAt(floatBitsToUint(p.w));
        if (itemModel(m) == kShadingGouraud) color = lightingModel(p.xyz, normalAt(i).xyz, m);
        vertexOut[i].color = vec4(color, 1.0);
    }
    vec4 clip = frame.viewProj * vec4(p.xyz, 1.0);
    vertexOut[i].clip = clip;
    vertexOut[i].window = projectVertex(clip);
}
